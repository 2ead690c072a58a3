// The equivalence test crosscheck and convergence judge by: a difference's 95 % interval inside the
// tolerance passes, beyond it fails, across it is not resolved; without a standard error the old rule.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "run/equivalence.h"

using namespace millsim;

TEST_SUITE("crosscheck") {
  TEST_CASE("equivalence: well inside with small noise passes, across the tolerance is not resolved, beyond it with small noise fails") {
    const Equivalence in = judge_equivalence(1.0, 0.5, 3.0);  // [0.02, 1.98]
    CHECK(in.verdict == Verdict::Pass);
    CHECK(in.noise_known());
    CHECK(in.lo == doctest::Approx(1.0 - 1.96 * 0.5));
    CHECK(in.hi == doctest::Approx(1.0 + 1.96 * 0.5));
    // Inside the tolerance, but its interval reaches beyond it: not resolved (the old rule said pass).
    CHECK(judge_equivalence(2.0, 1.0, 3.0).verdict == Verdict::NotResolved);
    // Beyond it, but its interval reaches inside: not resolved (the old rule said fail).
    CHECK(judge_equivalence(4.6, 2.0, 3.0).verdict == Verdict::NotResolved);
    const Equivalence out = judge_equivalence(5.0, 0.5, 3.0);  // [4.02, 5.98]
    CHECK(out.verdict == Verdict::Fail);
    CHECK(out.lo == doctest::Approx(4.02));
    // A standard error of 0 is known: the interval is the difference itself, and its edge counts as inside.
    CHECK(judge_equivalence(3.0, 0.0, 3.0).verdict == Verdict::Pass);
    CHECK(judge_equivalence(3.0, 0.0, 3.0).noise_known());
    CHECK(judge_equivalence(3.01, 0.0, 3.0).verdict == Verdict::Fail);
  }

  TEST_CASE("equivalence: the interval's lower end stops at 0 (a magnitude); a missing difference is missing") {
    const Equivalence e = judge_equivalence(0.5, 1.0, 3.0);
    CHECK(e.lo == 0.0);
    CHECK(e.hi == doctest::Approx(2.46));
    CHECK(e.verdict == Verdict::Pass);
    CHECK(judge_equivalence(NAN, 1.0, 3.0).verdict == Verdict::Missing);
    CHECK(judge_equivalence(NAN, NAN, 3.0).verdict == Verdict::Missing);
  }

  TEST_CASE("equivalence: without a standard error the difference alone is compared, and the noise is said to be unknown") {
    for (double se : {double(NAN), double(INFINITY), -1.0}) {
      const Equivalence a = judge_equivalence(2.9, se, 3.0), b = judge_equivalence(3.1, se, 3.0);
      CHECK(a.verdict == Verdict::Pass);
      CHECK(b.verdict == Verdict::Fail);
      CHECK_FALSE(a.noise_known());
      CHECK(std::isnan(a.lo));
      CHECK(std::isnan(a.hi));
    }
  }

  TEST_CASE("equivalence: the quoted paper-scene theta_B (5.1 deg apart, standard errors 1.9 and 1.8 deg) is not resolved, not failed") {
    const double se = std::sqrt(1.9 * 1.9 + 1.8 * 1.8);  // 2.62 deg
    const Equivalence e = judge_equivalence(5.1, se, 3.0);
    CHECK(e.verdict == Verdict::NotResolved);
    CHECK(e.lo == 0.0);
    CHECK(e.hi == doctest::Approx(10.23).epsilon(0.001));
  }

  TEST_CASE("equivalence: how much more statistics a not-resolved difference needs; the verdict of several") {
    // 2 +- 1.96 x 1 against 3: the interval's half-width must shrink from 1.96 to 1, (1.96 / 1)^2 the statistics.
    CHECK(resolving_factor(judge_equivalence(2.0, 1.0, 3.0)) == doctest::Approx(1.96 * 1.96));
    CHECK(resolving_factor(judge_equivalence(4.0, 1.0, 3.0)) == doctest::Approx(1.96 * 1.96));
    CHECK(std::isinf(resolving_factor(judge_equivalence(3.0, 1.0, 3.0))));  // on the tolerance: never resolves
    CHECK(std::isnan(resolving_factor(judge_equivalence(1.0, 0.1, 3.0))));  // resolved
    CHECK(overall_verdict({Verdict::Pass, Verdict::NotResolved, Verdict::Info}) == Verdict::NotResolved);
    CHECK(overall_verdict({Verdict::NotResolved, Verdict::Fail, Verdict::Pass}) == Verdict::Fail);
    CHECK(overall_verdict({Verdict::NotResolved, Verdict::Missing}) == Verdict::Missing);
    CHECK(overall_verdict({Verdict::Pass, Verdict::Info}) == Verdict::Pass);
    CHECK(overall_verdict({Verdict::Info}) == Verdict::Info);
    CHECK(overall_verdict({}) == Verdict::Info);
    CHECK(std::string(verdict_name(Verdict::NotResolved)) == "not_resolved");
  }
}
