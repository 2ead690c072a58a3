// millsim estimate --calibration DIR (--theta DEG [--se DEG] [--reading R] | --run RUNDIR)
// The fill level from an angle of maximum vibration (or a power draw), through a calibration's line.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "app/cli_util.h"
#include "app/commands.h"
#include "io/json_input.h"
#include "run/calibration.h"
#include "util/error.h"
#include "util/format.h"
#include "util/output.h"

namespace millsim::app {
namespace {

std::string fmt(const char* f, double v) { return format_number(f, v, "n/a"); }

std::string line(const std::string& reading, const Reading& rd, const FillEstimate& e) {
  std::string s = reading + " = " + fmt("%.2f", rd.value) + " " + reading_unit(reading) + " (se " + fmt("%.2f", rd.se) + "): ";
  if (!e.ok) return s + "no estimate (the calibration has no line for this reading, or the value is missing)";
  s += "fill " + fmt("%.1f", e.fill_pct) + " %, 95 % interval [" + fmt("%.1f", e.lo_pct) + ", " + fmt("%.1f", e.hi_pct) + "] %";
  if (!e.resolved) s += " (the calibration's slope is within 2 standard errors of 0: this reading does not resolve the fill)";
  return s;
}

}  // namespace

int cmd_estimate(int argc, char** argv) {
  cxxopts::Options opts(argv[0],
                        "Estimate the fill level from a reading, through the calibration line of `millsim calibrate`.\n"
                        "--theta gives an angle (deg, from C in the rotation direction) for --reading (default theta_B); --run reads\n"
                        "every reading from a run's summary.json. The interval (95 %) carries the reading's standard error (--se;\n"
                        "default: the calibration runs' typical one) and the line's uncertainty.");
  opts.add_options()("calibration", "calibration directory (with calibration.json)", cxxopts::value<std::string>())(
      "theta", "the measured angle of maximum vibration, deg (or, with --reading power, the power in kW)", cxxopts::value<double>())(
      "se", "standard error of the measured value (deg or kW)", cxxopts::value<double>())(
      "reading", "which calibration line: theta_B, charge_peak, shell_peak, sensor_peak, power",
      cxxopts::value<std::string>()->default_value("theta_B"))("run", "a run directory: estimate from every reading of its summary.json",
                                                               cxxopts::value<std::string>())("h,help", "print this help");
  auto r = parse_or_throw(opts, argc, argv);
  if (handle_help(opts, r)) return 0;
  require_option(r, "calibration", "millsim estimate", "a directory written by millsim calibrate");
  const std::string cal_path = join_path(r["calibration"].as<std::string>(), "calibration.json");
  const nlohmann::json cal = read_json_file(cal_path, "the --out directory of millsim calibrate");
  const JsonField calf(cal, cal_path);
  const JsonField readings = calf.at("readings");
  readings.object();
  auto fit_of = [&](const std::string& name) { return line_fit_from_json(readings.at(name).at("fit")); };
  if (r.count("run") == r.count("theta")) throw InputError("millsim estimate: give exactly one of --theta DEG and --run RUNDIR");
  auto text_or = [&](const char* key) { return calf.has(key) ? calf.at(key).string() : std::string("?"); };
  std::cout << "calibration: " << text_or("scene") << " (" << text_or("engine") << "), fills";
  const JsonField fills = calf.at("fills_pct");
  for (size_t i = 0; i < fills.array().size(); ++i)
    std::cout << " " << JsonField(fills.array()[i], cal_path, "fills_pct[" + std::to_string(i) + "]").number();
  std::cout << " %\n";
  if (r.count("theta")) {
    const std::string reading = r["reading"].as<std::string>();
    const auto& all = calibration_readings();
    if (std::find(all.begin(), all.end(), reading) == all.end())
      throw InputError("--reading: '" + reading + "' is not allowed; allowed: theta_B, charge_peak, shell_peak, sensor_peak, power");
    Reading rd;
    rd.value = r["theta"].as<double>();
    if (!std::isfinite(rd.value)) throw InputError("--theta: not a finite number; allowed: an angle in deg (or a power in kW)");
    if (reading != "power" && rd.value < 90) rd.value += 360;  // the calibration's angles lie in [90, 450)
    const LinearFit fit = fit_of(reading);
    const JsonField rj = readings.at(reading);
    rd.se = r.count("se") ? r["se"].as<double>() : (rj.has("typical_se") ? rj.at("typical_se").number_or_nan() : NAN);
    if (!r.count("se") && !(rd.se >= 0 && std::isfinite(rd.se)) && rj.has("typical_se") && !rj.at("typical_se").json().is_null())
      rj.at("typical_se").fail("not a standard error", "a finite value >= 0");
    if (!(rd.se >= 0) || !std::isfinite(rd.se)) throw InputError("--se: must be a finite value >= 0 (the calibration gives no typical one)");
    std::cout << line(reading, rd, estimate_fill(fit, rd.value, rd.se)) << "\n";
    return 0;
  }
  const std::string sp = join_path(r["run"].as<std::string>(), "summary.json");
  const Measurements s = read_summary(sp);
  std::cout << "run: " << r["run"].as<std::string>() << " (scene " << s.text("scene", "?") << ")\n";
  std::vector<std::pair<std::string, LinearFit>> fits;
  for (const auto& name : calibration_readings()) fits.emplace_back(name, fit_of(name));
  for (const auto& [name, fit] : fits) {
    const Reading rd = read_reading(s, name);
    std::cout << "  " << line(name, rd, estimate_fill(fit, rd.value, rd.se)) << "\n";
  }
  return 0;
}

}  // namespace millsim::app
