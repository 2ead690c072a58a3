// Crosscheck: the same scene and seed through both engines, compared metric by metric. The tolerances
// live here, in one table (crosscheck_metrics), and docs/crosscheck.md quotes them.
#pragma once

#include <string>
#include <vector>

#include "observe/measurements.h"

namespace millsim {

/// How a metric is compared.
enum class CrosscheckRule {
  Relative,   ///< |bullet - dem| <= tol * |mean of the two|
  Absolute,   ///< |bullet - dem| <= tol (in the metric's unit)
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
  std::string pass;            ///< "yes", "NO", "info", or "missing" (a value absent: counts as failed)
  double noise = 0;            ///< combined sampling error of the two values (NaN when not known), in abs_diff's unit
};

/// Compares two run summaries (Bullet first, DEM second).
std::vector<CrosscheckRow> compare_summaries(const Measurements& bullet, const Measurements& dem);

/// The header of crosscheck.csv: metric,unit,bullet,dem,abs_diff,rel_diff,rule,tolerance,tolerance_unit,pass
/// (abs_diff in the metric's unit, rel_diff a fraction, pass 1 or 0, empty for a metric not judged).
extern const char* const kCrosscheckCsvHeader;

/// The rows as CSV (header kCrosscheckCsvHeader).
std::string crosscheck_csv(const std::vector<CrosscheckRow>& rows);

/// The rows as a fixed-width text table.
std::string crosscheck_table(const std::vector<CrosscheckRow>& rows);

/// Rows that failed (pass is "NO" or "missing").
int crosscheck_failures(const std::vector<CrosscheckRow>& rows);

}  // namespace millsim
