// millsim calibrate SCENE --fill 0,5,10,15 --out DIR [--robustness] [--holdout 7.5] [--engine] [--jobs] [--set k=v]
// The fill-level meter: a fill sweep of one mill (theory and simulation), the calibration curve of every
// reading with its spread, held-out fill levels estimated back, and the robustness of the estimate to the
// ball load and the coal's contact coefficients.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <thread>

#include "app/child_runs.h"
#include "app/cli_util.h"
#include "app/commands.h"
#include "io/json_input.h"
#include "report/calibration_report.h"
#include "scene/scene_loader.h"
#include "theory/theory.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim::app {
namespace {

std::string num_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

/// The robustness variants: the paper's claim is that theta does not depend on the ball load or on the
/// coal's moisture (here: a wet coal's higher friction and lower restitution). The ball loads are the
/// scene's times 30/38 and 45/38: 30 t and 45 t for the paper's 38 t mill.
std::vector<CalibrationVariant> robustness_variants(const Scene& scene) {
  std::vector<CalibrationVariant> v;
  for (double k : {30.0 / 38.0, 45.0 / 38.0}) {
    const double kg = scene.balls.load_kg * k;
    const std::string tag = kg >= 1000 ? num_text(std::round(kg / 100) / 10) + "t" : num_text(std::round(kg)) + "kg";
    v.push_back({"ball_load_" + tag,
                 "ball load " + num_text(std::round(kg)) + " kg (" + num_text(std::round(k * 1000) / 10) + " % of the scene's " +
                     num_text(scene.balls.load_kg) + " kg)",
                 {"charge.ball_load_kg=" + num_text(kg)}});
  }
  std::vector<std::string> wet;
  for (const char* p : {"ball_coal", "coal_coal", "coal_wall"})
    wet.push_back(std::string("contact.") + p + ".friction=0.8"), wet.push_back(std::string("contact.") + p + ".restitution=0.1");
  v.push_back({"coal_wet", "coal contacts (coal-ball, coal-coal, coal-wall) with friction 0.8 and restitution 0.1 (a wet, sticky coal)", wet});
  return v;
}

}  // namespace

int cmd_calibrate(int argc, char** argv) {
  cxxopts::Options opts(argv[0],
                        "Fill-level calibration: runs SCENE at each --fill level (coal added per Eq. (1)), and writes the calibration\n"
                        "curve of every reading (theta_B, the shell impact-map peaks, the shell sensor's peak, the power) with\n"
                        "its spread: calibration.csv, calibration.json (for millsim estimate), calibration.png, report.md.\n"
                        "--holdout runs fill levels outside the fit and estimates them back (holdout.csv); --robustness repeats\n"
                        "the sweep with a 30 t and a 45 t ball load and a wet coal (robustness.csv, robustness.png).");
  add_scene_option(opts, "scene file of the mill and ball load (its coal, if any, sets the coal's properties)");
  opts.add_options()("fill", "fill levels of the calibration, % (comma-separated)", cxxopts::value<std::string>()->default_value("0,5,10,15"))(
      "holdout", "fill levels to estimate back, % (comma-separated; not used in the fit)", cxxopts::value<std::string>()->default_value(""))(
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
  opts.add_options()("h,help", "print this help");
  auto r = parse_or_throw(opts, argc, argv);
  if (handle_help(opts, r)) return 0;
  const std::string path = scene_arg(r, "millsim calibrate", "scenes/paper/mill.toml");
  const std::string out_dir = out_arg(r, "millsim calibrate");
  const std::string engine = engine_kind_name(parse_engine(r["engine"].as<std::string>()));
  // Fill levels in percent, 0 to 40; the hold-out list may be empty.
  NumberListRule fill_rule{0, 40, "fill levels in percent, 0 to 40", false, "is not allowed"};
  const std::vector<double> fills = parse_number_list(r["fill"].as<std::string>(), "--fill", fill_rule);
  fill_rule.allow_empty = true;
  const std::vector<double> holdout = parse_number_list(r["holdout"].as<std::string>(), "--holdout", fill_rule);
  if (fills.size() < 2) throw InputError("--fill: at least two fill levels are needed for a calibration line");
  const double coal_r = r["coal-radius"].as<double>();
  if (!(coal_r >= 0)) throw InputError("--coal-radius: must be >= 0 m");
  const int jobs = jobs_arg(r);
  const std::vector<std::string> user = set_args(r);

  // The scene as written (without the sweep's overrides): whether it has coal, and the coal's radius.
  const Scene written = load_scene(path, {});
  std::vector<CalibrationVariant> variants = {{"baseline", "the scene as given", {}}};
  if (r.count("robustness")) {
    const auto v = robustness_variants(load_scene(path, user));
    variants.insert(variants.end(), v.begin(), v.end());
  }
  // Every run's scene, loaded and validated before anything runs.
  struct Planned {
    CalibrationRun run;
    ChildRun child;
  };
  std::vector<Planned> plan;
  const std::string& dir = out_dir;
  auto add = [&](const CalibrationVariant& v, double fill, bool held) {
    const bool coal_variant = v.name == "coal_wet";
    if (coal_variant && fill == 0) return;  // no coal: the baseline run stands in
    std::vector<std::string> sets = {"outputs.tracker=true", "outputs.profile=true", "outputs.shell_impacts=true", "outputs.shell_sensor=true",
                                     "engine.kind=" + engine};
    if (fill > 0 || written.coal.present) sets.push_back("charge.coal.fill_pct=" + num_text(fill));
    if (fill > 0 && coal_r > 0) sets.push_back("charge.coal.radius_m=" + num_text(coal_r));
    sets.insert(sets.end(), user.begin(), user.end());
    sets.insert(sets.end(), v.sets.begin(), v.sets.end());
    if (engine == "dem" && jobs > 1)
      sets.push_back("engine.dem.threads=" + std::to_string(std::max(1u, std::thread::hardware_concurrency() / unsigned(jobs))));
    const Scene sc = load_scene(path, sets);
    Planned p;
    p.run.variant = v.name;
    p.run.fill_pct = fill;
    p.run.holdout = held;
    p.run.theory_theta_deg = theory_at_fill(sc, fill / 100, CosAlphaRounding::Exact).theta_deg;
    p.run.run_dir = "runs/" + v.name + (held ? "_holdout" : "") + "_fill" + num_text(fill);
    p.child = {v.name + (held ? " holdout " : " ") + num_text(fill) + " %", path, sets, join_path(dir, p.run.run_dir), sc.resolved_toml,
               child_run_cost(sc)};  // the fullest mills start first
    plan.push_back(std::move(p));
  };
  for (const auto& v : variants)
    for (double f : fills) add(v, f, false);
  for (double f : holdout) add(variants.front(), f, true);

  make_output_dir(dir);
  make_output_dir(join_path(dir, "runs"));
  const auto t0 = std::chrono::steady_clock::now();
  if (!quiet(r))
    std::cerr << "millsim calibrate: " << plan.size() << " runs, engine " << engine << ", " << jobs << " in parallel -> " << dir << std::endl;
  const bool report_only = r.count("report-only") > 0;
  // Runs of the same mill, charge and contact laws start from one settled bed (unless --own-beds).
  if (!report_only)
    for (auto& p : plan) {
      const std::vector<std::string> sets = sets_with_shared_bed(r, load_scene(path, p.child.sets), p.child.sets, dir);
      if (sets.size() != p.child.sets.size()) p.child.sets = sets, p.child.scene_toml = load_scene(path, sets).resolved_toml;
    }
  std::vector<ChildRun> children;
  for (const auto& p : plan) children.push_back(p.child);
  if (!report_only && !run_children(children, jobs, quiet(r), r.count("restart") > 0)) {
    std::cerr << "millsim calibrate: interrupted; the stopped runs left checkpoints: the same command resumes them (finished runs are kept)" << std::endl;
    return kExitInterrupted;
  }
  std::vector<CalibrationRun> runs;
  bool failed = false;
  std::vector<std::string> verdict;
  // The runs' summary.json files are read back (with --report-only, whatever the folder holds) by the one
  // summary reader: an entry of an unexpected type is bad input naming the file and the entry.
  for (size_t k = 0; k < plan.size(); ++k) {
    CalibrationRun c = plan[k].run;
    const std::string sp = join_path(dir, c.run_dir + "/summary.json");
    if (!std::ifstream(sp))
      throw RunError("calibration run " + plan[k].child.name + " wrote no summary.json (see " + join_path(dir, c.run_dir + ".log") + ")");
    c.summary = read_summary(sp);
    c.wall_s = report_only || children[k].reuse != RunReuse::Start ? (c.summary.has("wall_s") ? c.summary.number("wall_s") : 0.0) : children[k].wall_s;
    failed = failed || (!report_only && children[k].status != 0) || c.summary.flag("failed");
    runs.push_back(std::move(c));
  }
  CalibrationSettings st;
  st.scene = path;
  st.engine = engine;
  st.coal_radius_m = coal_r > 0 ? coal_r : written.coal.radius_m;
  st.overrides = user;
  st.jobs = jobs;
  st.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (report_only) {
    st.wall_s = 0;
    for (const auto& c : runs) st.wall_s += c.wall_s;
  }
  verdict = write_calibration_report(dir, runs, variants, st);
  std::cout << "millsim calibrate: " << runs.size() << " runs; wrote " << join_path(dir, "report.md") << "\n";
  for (const auto& v : verdict) std::cout << "  " << v << "\n";
  if (failed) std::cerr << "millsim calibrate: a run failed or was stopped by a health check; see its log under " << join_path(dir, "runs") << "\n";
  return failed ? kExitRun : 0;
}

}  // namespace millsim::app
