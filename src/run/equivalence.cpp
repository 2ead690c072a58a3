#include "run/equivalence.h"

#include <algorithm>
#include <limits>

namespace millsim {

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::Pass:
      return "pass";
    case Verdict::Fail:
      return "fail";
    case Verdict::NotResolved:
      return "not_resolved";
    case Verdict::Missing:
      return "missing";
    case Verdict::Info:
      return "info";
  }
  return "info";
}

Equivalence judge_equivalence(double diff, double se, double tolerance) {
  Equivalence e;
  e.diff = diff;
  e.se = std::isfinite(se) && se >= 0 ? se : NAN;
  e.tolerance = tolerance;
  if (std::isnan(diff)) {
    e.verdict = Verdict::Missing;
    return e;
  }
  if (!e.noise_known()) {
    e.verdict = diff <= tolerance ? Verdict::Pass : Verdict::Fail;
    return e;
  }
  const double half = kEquivalenceZ * e.se;
  e.lo = std::max(0.0, diff - half);
  e.hi = diff + half;
  e.verdict = e.hi <= tolerance ? Verdict::Pass : (diff - half > tolerance ? Verdict::Fail : Verdict::NotResolved);
  return e;
}

double resolving_factor(const Equivalence& e) {
  if (e.verdict != Verdict::NotResolved) return NAN;
  const double gap = std::abs(e.tolerance - e.diff);
  if (!(gap > 0)) return std::numeric_limits<double>::infinity();
  const double r = kEquivalenceZ * e.se / gap;
  return r * r;
}

Verdict overall_verdict(const std::vector<Verdict>& verdicts) {
  // In the order of precedence: the first found of these decides.
  for (Verdict v : {Verdict::Fail, Verdict::Missing, Verdict::NotResolved, Verdict::Pass})
    if (std::find(verdicts.begin(), verdicts.end(), v) != verdicts.end()) return v;
  return Verdict::Info;
}

}  // namespace millsim
