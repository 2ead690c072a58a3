#include "report/fill_estimate_report.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "util/error.h"
#include "util/format.h"
#include "util/output.h"

namespace millsim {
namespace {

std::string fmt(const char* f, double v) { return format_number(f, v, "n/a"); }

/// "theta_B = 250.00 deg (se 1.20): fill 10.3 %, 95 % interval [8.1, 12.5] %", or why there is no estimate.
std::string line(const std::string& reading, const Reading& rd, const FillEstimate& e) {
  // An angle printed in [0, 360) as every table prints it (the estimate takes it on the calibration's branch).
  const std::string value = std::string(reading_unit(reading)) == "deg" ? theta_text(rd.value, 2, "n/a") : fmt("%.2f", rd.value);
  std::string s = reading + " = " + value + " " + reading_unit(reading) + " (se " + fmt("%.2f", rd.se) + "): ";
  if (!e.ok) return s + "no estimate (the calibration has no line for this reading, or the value is missing)";
  s += "fill " + fmt("%.1f", e.fill_pct) + " %, 95 % interval [" + fmt("%.1f", e.lo_pct) + ", " + fmt("%.1f", e.hi_pct) + "] %";
  if (!e.resolved) s += " (the calibration's slope is within 2 standard errors of 0: this reading does not resolve the fill)";
  return s;
}

}  // namespace

CalibrationFile::CalibrationFile(const std::string& dir)
    : path_(join_path(dir, "calibration.json")), json_(read_json_file(path_, "the --out directory of millsim calibrate")) {
  readings().object();
}

void CalibrationFile::print_heading(std::ostream& out) const {
  const JsonField cal(json_, path_);
  auto text_or = [&](const char* key) { return cal.has(key) ? cal.at(key).string() : std::string("?"); };
  out << "calibration: " << text_or("scene") << " (" << text_or("engine") << "), fills";
  const JsonField fills = cal.at("fills_pct");
  for (size_t i = 0; i < fills.array().size(); ++i) out << " " << JsonField(fills.array()[i], path_, "fills_pct[" + std::to_string(i) + "]").number();
  out << " %\n";
}

std::string CalibrationFile::estimate_line(const std::string& reading, double value, std::optional<double> se) const {
  const auto& all = calibration_readings();
  if (std::find(all.begin(), all.end(), reading) == all.end())
    throw InputError("--reading: '" + reading + "' is not allowed; allowed: " + calibration_readings_text());
  Reading rd;
  rd.value = value;
  if (!std::isfinite(rd.value)) throw InputError("--theta: not a finite number; allowed: an angle in deg (or a power in kW)");
  if (reading != "power" && rd.value < 90) rd.value += 360;  // the calibration's angles lie in [90, 450)
  const LinearFit f = fit(reading);
  const JsonField rj = readings().at(reading);
  rd.se = se ? *se : (rj.has("typical_se") ? rj.at("typical_se").number_or_nan() : NAN);
  if (!se && !(rd.se >= 0 && std::isfinite(rd.se)) && rj.has("typical_se") && !rj.at("typical_se").json().is_null())
    rj.at("typical_se").fail("not a standard error", "a finite value >= 0");
  if (!(rd.se >= 0) || !std::isfinite(rd.se)) throw InputError("--se: must be a finite value >= 0 (the calibration gives no typical one)");
  return line(reading, rd, estimate_fill(f, rd.value, rd.se));
}

void CalibrationFile::print_run_estimates(const std::string& run_dir, std::ostream& out) const {
  const Measurements s = read_summary(join_path(run_dir, "summary.json"));
  out << "run: " << run_dir << " (scene " << s.text("scene", "?") << ")\n";
  std::vector<std::pair<std::string, LinearFit>> fits;
  // A calibration made before a reading existed has no line for it: that reading is left out.
  for (const auto& name : calibration_readings())
    if (readings().has(name)) fits.emplace_back(name, fit(name));
  for (const auto& [name, f] : fits) {
    const Reading rd = read_reading(s, name);
    out << "  " << line(name, rd, estimate_fill(f, rd.value, rd.se)) << "\n";
  }
}

}  // namespace millsim
