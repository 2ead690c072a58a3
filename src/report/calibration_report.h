// Calibration report: the tables, figures and report.md of `millsim calibrate` — the calibration curves of
// every reading against the fill level (calibration.csv, calibration.json for `millsim estimate`,
// calibration.png), the robustness of the estimate to the ball load and the coal (robustness.csv,
// robustness.png) and the estimates of held-out fill levels (holdout.csv).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "observe/measurements.h"

namespace millsim {

/// One finished run of the sweep.
struct CalibrationRun {
  std::string variant;            ///< "baseline" or a robustness variant
  double fill_pct = 0;            ///< fill level, Eq. (1). %
  bool holdout = false;           ///< a held-out fill level (estimated back, not fitted)
  double theory_theta_deg = NAN;  ///< the paper's theta at this fill for this variant's mill and load. deg
  Measurements summary;           ///< the run's measurements (summary.json)
  std::string run_dir;            ///< relative to the calibration directory
  double wall_s = 0;              ///< s
};

/// A variant of the scene (the baseline has no overrides).
struct CalibrationVariant {
  std::string name;               ///< e.g. "ball_load_30t"
  std::string description;        ///< one line for the report
  std::vector<std::string> sets;  ///< scene overrides
};

struct CalibrationSettings {
  std::string scene, engine;
  double coal_radius_m = 0;  ///< m
  std::vector<std::string> overrides;
  int jobs = 1;
  double wall_s = 0;  ///< s
};

/// Writes every output into `dir`; returns the lines of the verdict for stdout.
std::vector<std::string> write_calibration_report(const std::string& dir, const std::vector<CalibrationRun>& runs,
                                                  const std::vector<CalibrationVariant>& variants, const CalibrationSettings& s);

}  // namespace millsim
