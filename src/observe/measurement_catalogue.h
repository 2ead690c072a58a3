// The catalogue of everything a run publishes into its summary: every name, its kind, its unit and its
// meaning, in one table. Observers publish only names listed here (Measurements refuses others), the
// summary.json reader reads only these, and `millsim keys --summary` prints the table as the reference.
//
// Angles are in degrees, measured on the shell from its lowest point C in the direction of the shell's
// rotation (0 = C, 90 = level with the axis on the rising side, 180 = top). Coordinates (y, z) are in the
// mill's cross-section: x the axis, z up, the charge lifted on the -y side.
#pragma once

#include <string>
#include <vector>

namespace millsim {

enum class MeasureKind {
  Number,  ///< a real number (null in JSON when it is not defined: NaN)
  Count,   ///< an integer (counts, indices, seeds)
  Pair,    ///< two real numbers (y, z) of the mill's cross-section
  Text,    ///< a string
  Flag,    ///< true or false
  Counts,  ///< an object of named integer counts (the health checks)
};

struct MeasureSpec {
  const char* name;  ///< the summary.json key
  MeasureKind kind;
  const char* unit;     ///< SI unit ("1" for dimensionless, "count" for counts, "" for text and flags)
  const char* meaning;  ///< one line
};

/// Every summary entry, in documentation order (run facts first, then each observer's).
const std::vector<MeasureSpec>& measurement_catalogue();
/// The entry named `name`, or nullptr.
const MeasureSpec* find_measurement(const std::string& name);
/// "number", "count", "pair (y, z)", "text", "flag", "counts".
const char* kind_name(MeasureKind k);
/// The catalogue as a markdown table (name, kind, unit, meaning).
std::string measurement_catalogue_markdown();

}  // namespace millsim
