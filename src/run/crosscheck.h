// Crosscheck: the same scene and seed through both engines, compared metric by metric. The tolerances
// live here, in one table (crosscheck_metrics), and docs/crosscheck.md quotes them. A difference is judged
// with its sampling noise as an equivalence test (run/equivalence.h): pass, fail or not resolved.
#pragma once

#include <string>
#include <vector>

#include "observe/measurements.h"
#include "run/equivalence.h"

namespace millsim {

/// How a metric is compared.
enum class CrosscheckRule {
  Relative,   ///< |bullet - dem| / |mean of the two| against tol, its standard error divided by |mean| too
  Absolute,   ///< |bullet - dem| against tol (in the metric's unit)
  EachBelow,  ///< each engine's own value <= tol (a self-check, such as the torque balance error)
  Info,       ///< reported, not judged (wall time)
};

struct CrosscheckMetric {
  const char* metric;  ///< the CSV's metric name (with its unit)
  const char* key;     ///< the measurement it is read from
  CrosscheckRule rule;
  double tolerance;  ///< in the rule's terms (fraction, metric unit or bound)
  const char* why;   ///< the reason for the tolerance
};

/// The metrics and their tolerances.
const std::vector<CrosscheckMetric>& crosscheck_metrics();

struct CrosscheckRow {
  std::string metric;
  std::string unit;            ///< the metric's unit (the measurement catalogue's; "1" for fractions)
  double bullet = 0, dem = 0;  ///< the two engines' values (NaN when an engine did not produce it)
  double abs_diff = 0;         ///< |bullet - dem|
  double rel_diff = 0;         ///< abs_diff / |mean|
  std::string rule;            ///< "relative", "absolute", "each_below" or "info" (CrosscheckRule)
  double tolerance_value = 0;  ///< the rule's bound in tolerance_unit (NaN for info)
  std::string tolerance_unit;  ///< "1" for a relative bound (a fraction of the mean), else the metric's unit ("" for info)
  std::string tolerance;       ///< the rule in words for the console table, e.g. "rel 0.1", "abs 3", "each <= 0.02"
  double noise = 0;            ///< standard error of the difference, sqrt(se_bullet^2 + se_dem^2) (NaN when not known), in abs_diff's unit
  /// The verdict (every rule: each_below and info as before) and, for a relative or absolute rule, the
  /// difference, its standard error and its 95 % interval as judged, in tolerance_unit.
  Equivalence judged;
};

/// Compares two run summaries (Bullet first, DEM second).
std::vector<CrosscheckRow> compare_summaries(const Measurements& bullet, const Measurements& dem);

/// The header of crosscheck.csv:
/// metric,unit,bullet,dem,abs_diff,rel_diff,rule,tolerance,tolerance_unit,pass,verdict,noise,diff_lo,diff_hi,noise_known
/// (abs_diff and noise in the metric's unit, rel_diff a fraction; pass 1 for a pass, 0 otherwise, empty for
/// a metric not judged; verdict's word (equivalence.h); diff_lo, diff_hi the difference's 95 % interval in
/// tolerance_unit, empty when its noise is not known; noise_known 1/0, empty for each_below and info).
extern const char* const kCrosscheckCsvHeader;

/// The rows as CSV (header kCrosscheckCsvHeader).
std::string crosscheck_csv(const std::vector<CrosscheckRow>& rows);

/// The rows as a fixed-width text table.
std::string crosscheck_table(const std::vector<CrosscheckRow>& rows);

/// Rows that failed (verdict fail or missing).
int crosscheck_failures(const std::vector<CrosscheckRow>& rows);

/// Rows not resolved (their difference's interval straddles the tolerance).
int crosscheck_unresolved(const std::vector<CrosscheckRow>& rows);

/// The run.duration_s at which the not-resolved rows would resolve, if their differences stay and their
/// standard errors fall as one over the square root of the statistics window (duration_s - startup_s):
/// startup_s + that window x the largest resolving_factor, at least twice the window, at most max_s. s
double extended_duration_s(const std::vector<CrosscheckRow>& rows, double startup_s, double duration_s, double max_s);

}  // namespace millsim
