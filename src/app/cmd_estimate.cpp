// millsim estimate --calibration DIR (--theta DEG [--se DEG] [--reading R] | --run RUNDIR)
// The fill level from an angle of maximum vibration (or a power draw), through a calibration's line
// (report/fill_estimate_report.h).
#include <iostream>
#include <optional>

#include "app/cli_util.h"
#include "app/commands.h"
#include "report/fill_estimate_report.h"
#include "run/calibration.h"
#include "util/error.h"

namespace millsim::app {

int cmd_estimate(int argc, char** argv) {
  cxxopts::Options opts(argv[0],
                        "Estimate the fill level from a reading, through the calibration line of `millsim calibrate`.\n"
                        "--theta gives an angle (deg, from C in the rotation direction) for --reading (default theta_B); --run reads\n"
                        "every reading from a run's summary.json. The interval (95 %) carries the reading's standard error (--se;\n"
                        "default: the calibration runs' typical one) and the line's uncertainty.");
  opts.add_options()("calibration", "calibration directory (with calibration.json)", cxxopts::value<std::string>())(
      "theta", "the measured angle of maximum vibration, deg (or, with --reading power, the power in kW)", cxxopts::value<double>())(
      "se", "standard error of the measured value (deg or kW)", cxxopts::value<double>())(
      "reading", "which calibration line: " + calibration_readings_text(),
      cxxopts::value<std::string>()->default_value("theta_B"))("run", "a run directory: estimate from every reading of its summary.json",
                                                               cxxopts::value<std::string>());
  cxxopts::ParseResult r;
  if (!parse_command(opts, argc, argv, r)) return 0;
  require_option(r, "calibration", "millsim estimate", "a directory written by millsim calibrate");
  const CalibrationFile cal(r["calibration"].as<std::string>());
  if (r.count("run") == r.count("theta")) throw InputError("millsim estimate: give exactly one of --theta DEG and --run RUNDIR");
  cal.print_heading(std::cout);
  if (r.count("theta")) {
    const std::optional<double> se = r.count("se") ? std::optional<double>(r["se"].as<double>()) : std::nullopt;
    std::cout << cal.estimate_line(r["reading"].as<std::string>(), r["theta"].as<double>(), se) << "\n";
  } else {
    cal.print_run_estimates(r["run"].as<std::string>(), std::cout);
  }
  return 0;
}

}  // namespace millsim::app
