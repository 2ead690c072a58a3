// FillEstimateReport: what `millsim estimate` prints, the fill level estimated from a reading through the
// calibration line of `millsim calibrate` (DIR/calibration.json; run/calibration.h inverts the line): a
// heading naming the calibration, and a line per estimate with its 95 % interval, from one measured value
// or from every reading of a run's summary.json.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>

#include "run/calibration.h"

namespace millsim {

/// A calibration.json read back for estimates.
class CalibrationFile {
 public:
  /// Reads DIR/calibration.json. Throws InputError naming the file when it cannot be read, is not JSON,
  /// or has no "readings" object.
  explicit CalibrationFile(const std::string& dir);

  /// Prints "calibration: SCENE (ENGINE), fills 0 5 10 15 %".
  void print_heading(std::ostream& out) const;

  /// The estimate line of a measured value of `reading` (deg; an angle below 90 deg is taken a turn on, as
  /// the calibration's lie in [90, 450); kW for power) with standard error `se` (none given: the
  /// calibration's typical one). Refusals name the options of millsim estimate (--reading, --theta, --se).
  std::string estimate_line(const std::string& reading, double value, std::optional<double> se) const;

  /// Prints "run: DIR (scene NAME)" and the estimate line of every reading of DIR/summary.json.
  void print_run_estimates(const std::string& run_dir, std::ostream& out) const;

 private:
  JsonField readings() const { return JsonField(json_, path_).at("readings"); }
  LinearFit fit(const std::string& reading) const { return line_fit_from_json(readings().at(reading).at("fit")); }

  std::string path_;
  nlohmann::json json_;
};

}  // namespace millsim
