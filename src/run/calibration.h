// Calibration: the fill-level meter the paper proposes, built from simulated runs. A fill sweep gives,
// for each reading (an angle of maximum vibration, or the power draw), the calibration curve
// reading(fill) with its spread; a weighted straight line through it is inverted to estimate the fill
// level of a new reading, with an interval that carries both the reading's own noise and the line's.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>
#include "io/json_input.h"
#include "observe/measurements.h"
#include "util/stats.h"

namespace millsim {

/// A reading of one run: value and standard error (NaN when the run does not give it).
struct Reading {
  double value = NAN;  ///< deg for the angles (unwrapped into [90, 450)), kW for the power
  double se = NAN;     ///< standard error of the value, same unit
};

/// The readings a calibration uses, in report order:
///   theta_B      median shell angle B of the tracked flights' impacts on the charge (paper, Sect. 2)
///   charge_peak  peak of the impact-energy map at B (ShellImpactMap, the paper's construction)
///   shell_peak   peak of the direct shell impact-energy map (ShellImpactMap)
///   sensor_peak  peak of the synthetic shell sensors (ShellSensor: the high-passed force within reach of a point)
///   vibration_peak  peak of the elastic shell's band RMS by angle (ShellVibration, Part II's method; DEM runs:
///                Bullet's step is too coarse for the shell's modes)
///   vibration4_peak  peak of the same accelerometers' band-passed fourth moment by angle (weights the toe's
///                impacts above the bed's steady chatter; docs/vibration.md, "The peak's width"; DEM runs)
///   power        drive power of the full mill (PowerMeter), kW
const std::vector<std::string>& calibration_readings();
/// The readings as a comma-separated list (for "allowed: ..." messages).
std::string calibration_readings_text();
/// "deg" or "kW".
const char* reading_unit(const std::string& reading);
/// The reading from a run's measurements, with the standard error the run published with it.
Reading read_reading(const Measurements& summary, const std::string& reading);

/// The calibration line is a weighted_line_fit (util/stats.h); calibration.json holds it as to_json writes it.
nlohmann::json to_json(const LinearFit& f);
/// A line as calibration.json holds it (to_json); refuses missing or mistyped fields, negative variances and
/// a covariance no variance allows, naming the file and field.
LinearFit line_fit_from_json(const JsonField& j);

/// A fill level estimated from one reading.
struct FillEstimate {
  bool ok = false;                    ///< the calibration line exists and has a non-zero slope
  bool resolved = false;              ///< the line's slope differs from 0 by more than 2 standard errors
  double fill_pct = NAN;              ///< (value - a) / b. %
  double sd_pct = NAN;                ///< standard deviation of the estimate (reading noise and line uncertainty). %
  double lo_pct = NAN, hi_pct = NAN;  ///< 95 % interval, fill_pct -+ 1.96 sd_pct. %
};
/// Inverts the line at `value` with the reading's standard error `value_se` (delta method).
FillEstimate estimate_fill(const LinearFit& fit, double value, double value_se);

}  // namespace millsim
