// Equivalence: a difference judged against its tolerance together with its sampling noise, as an
// equivalence test. The difference's 95 % interval, |diff| ± 1.96 x its standard error, lies inside the
// tolerance (pass), entirely beyond it (fail: |diff| - 1.96 se > tol) or straddles it (not resolved: the
// runs are too short to say). A difference whose standard error is not known is judged on its value
// alone, as before the noise was counted, and says so (noise_known). crosscheck and convergence judge
// their metrics by it.
#pragma once

#include <cmath>
#include <vector>

namespace millsim {

/// z of the two-sided 95 % interval of a normally distributed estimate.
inline constexpr double kEquivalenceZ = 1.96;

/// What a judged metric comes to.
enum class Verdict {
  Pass,         ///< within the tolerance (its interval entirely, when the noise is known)
  Fail,         ///< beyond it (its interval entirely, when the noise is known)
  NotResolved,  ///< the interval straddles the tolerance
  Missing,      ///< a value was not produced: counts as failed
  Info,         ///< reported, not judged
};

/// The verdict's word in the CSVs and tables: "pass", "fail", "not_resolved", "missing", "info".
const char* verdict_name(Verdict v);

/// One judged difference, every number in the tolerance's unit.
struct Equivalence {
  Verdict verdict = Verdict::Info;
  double diff = NAN;          ///< |difference| judged (NaN: missing)
  double se = NAN;            ///< its standard error (NaN: not known)
  double tolerance = NAN;     ///< the bound
  double lo = NAN, hi = NAN;  ///< its 95 % interval, max(0, diff - z se) and diff + z se (NaN: se not known)
  /// The verdict judged the interval, not the difference alone.
  bool noise_known() const { return std::isfinite(se); }
};

/// Judges |difference| `diff` (>= 0; NaN: a value missing) with standard error `se` (NaN or infinite: not
/// known) against `tolerance`: Pass when diff + z se <= tolerance, Fail when diff - z se > tolerance,
/// NotResolved otherwise; without a standard error Pass when diff <= tolerance, else Fail.
Equivalence judge_equivalence(double diff, double se, double tolerance);

/// How many times its statistics a not-resolved judgement needs for its interval to clear the tolerance,
/// if the difference stays and the standard error falls as one over the square root of the statistics:
/// (z se / |tolerance - diff|)^2 (infinite when diff == tolerance); NaN for any other verdict.
double resolving_factor(const Equivalence& e);

/// The verdict of several judged metrics: Fail when one fails, else Missing when one is missing, else
/// NotResolved when one is not resolved, else Pass; Info (judged nothing) when all are Info or none given.
Verdict overall_verdict(const std::vector<Verdict>& verdicts);

}  // namespace millsim
