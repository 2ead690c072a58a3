// millsim calibrate SCENE --fill 0,5,10,15 --out DIR [--robustness] [--holdout 7.5] [--engine] [--jobs] [--set k=v]
// The fill-level meter: a fill sweep of one mill (theory and simulation), the calibration curve of every
// reading with its spread, held-out fill levels estimated back, and the robustness of the estimate to the
// ball load and the coal's contact coefficients.
#include "app/cli_util.h"
#include "app/commands.h"
#include "report/calibration_sweep.h"

namespace millsim::app {

int cmd_calibrate(int argc, char** argv) {
  cxxopts::Options opts(argv[0],
                        "Fill-level calibration: runs SCENE at each --fill level (coal added per Eq. (1)), and writes the calibration\n"
                        "curve of every reading (theta_B, the shell impact-map peaks, the shell sensor's peak, the power) with\n"
                        "its spread: calibration.csv, calibration.json (for millsim estimate), calibration.png, report.md.\n"
                        "--holdout runs fill levels outside the fit and estimates them back (holdout.csv); --robustness repeats\n"
                        "the sweep with a 30 t and a 45 t ball load and a wet coal (robustness.csv, robustness.png).");
  add_scene_option(opts, "scene file of the mill and ball load (its coal, if any, sets the coal's properties)");
  opts.add_options()("fill", "fill levels of the calibration, % (comma-separated)", cxxopts::value<std::string>()->default_value("0,5,10,15"))(
      "holdout", "fill levels to estimate back, % (comma-separated; not used in the fit)", cxxopts::value<std::string>())(
      "robustness", "also run the sweep with 30 t and 45 t of balls and a wet coal");
  add_engine_option(opts, "engine: bullet or dem", "bullet");
  opts.add_options()("coal-radius", "coal sphere radius, m (0 = the scene's; default 0.02 as the study's default fidelity)",
                     cxxopts::value<double>()->default_value("0.02"))("jobs", "runs in parallel (0 = one per core)",
                                                                      cxxopts::value<int>()->default_value("0"))(
      "report-only", "do not run: rewrite the tables and figures from the runs already in DIR/runs")(
      "own-beds", "every run settles its own charge (default: runs of the same mill, charge and contact laws start from one bed settled by the DEM engine, kept in DIR/beds)")(
      "restart", "run everything from the start (by default a run DIR/runs holds for the same scene is kept if finished, resumed if it left a checkpoint)");
  add_set_option(opts, "override a scene key in every run, section.key=value (repeatable)");
  add_out_option(opts);
  add_quiet_option(opts);
  cxxopts::ParseResult r;
  if (!parse_command(opts, argc, argv, r)) return 0;
  CalibrationRequest q;
  q.scene_path = scene_arg(r, "millsim calibrate", "scenes/paper/mill.toml");
  q.dir = out_arg(r, "millsim calibrate");
  q.engine = engine_kind_name(parse_engine(r["engine"].as<std::string>()));
  // Fill levels in percent, 0 to 40; the hold-out list may be empty.
  NumberListRule fill_rule{0, 40, "fill levels in percent, 0 to 40", false, "is not allowed"};
  q.fills = parse_number_list(r["fill"].as<std::string>(), "--fill", fill_rule);
  fill_rule.allow_empty = true;
  q.holdout = parse_number_list(text_arg(r, "holdout"), "--holdout", fill_rule);
  q.robustness = r.count("robustness") > 0;
  q.coal_radius_m = r["coal-radius"].as<double>();
  q.sweep = sweep_args(r, q.dir, jobs_arg(r));
  q.sets = set_args(r);
  q.report_only = r.count("report-only") > 0;
  return run_calibration(q);
}

}  // namespace millsim::app
