#include "report/calibration_sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>

#include "scene/scene_loader.h"
#include "theory/theory.h"
#include "util/error.h"
#include "util/format.h"
#include "util/output.h"

namespace millsim {
namespace {

/// A number as the run folders and overrides write it (10 significant digits).
std::string num_text(double v) { return format_number("%.10g", v); }

}  // namespace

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

std::vector<CalibrationPlanItem> plan_calibration(const CalibrationRequest& q, const std::vector<CalibrationVariant>& variants) {
  // The scene as written (without the sweep's overrides): whether it has coal.
  const bool written_coal = load_scene(q.scene_path, {}).coal.present;
  const int jobs = q.sweep.jobs;
  std::vector<CalibrationPlanItem> plan;
  auto add = [&](const CalibrationVariant& v, double fill, bool held) {
    if (v.name == "coal_wet" && fill == 0) return;  // no coal: the baseline run stands in
    std::vector<std::string> sets = {"outputs.tracker=true", "outputs.profile=true", "outputs.shell_impacts=true", "outputs.shell_sensor=true",
                                     "engine.kind=" + q.engine};
    for (const auto& s : sweep_vibration_sets(q.engine)) sets.push_back(s);  // the DEM's runs: the elastic shell
    if (fill > 0 || written_coal) sets.push_back("charge.coal.fill_pct=" + num_text(fill));
    if (fill > 0 && q.coal_radius_m > 0) sets.push_back("charge.coal.radius_m=" + num_text(q.coal_radius_m));
    sets.insert(sets.end(), q.sets.begin(), q.sets.end());
    sets.insert(sets.end(), v.sets.begin(), v.sets.end());
    for (const auto& t : sweep_thread_sets(q.engine, jobs)) sets.push_back(t);
    CalibrationPlanItem p;
    p.run.variant = v.name;
    p.run.fill_pct = fill;
    p.run.holdout = held;
    p.run.run_dir = "runs/" + v.name + (held ? "_holdout" : "") + "_fill" + num_text(fill);
    p.sweep = make_sweep_run(v.name + (held ? " holdout " : " ") + num_text(fill) + " %", q.scene_path, sets, join_path(q.dir, p.run.run_dir));
    p.run.theory_theta_deg = theory_at_fill(p.sweep.scene, fill / 100, CosAlphaRounding::Exact).theta_deg;
    plan.push_back(std::move(p));  // the fullest mills start first
  };
  for (const auto& v : variants)
    for (double f : q.fills) add(v, f, false);
  for (double f : q.holdout) add(variants.front(), f, true);
  return plan;
}

int run_calibration(const CalibrationRequest& q, const RunLauncher& launch) {
  if (q.fills.size() < 2) throw InputError("--fill: at least two fill levels are needed for a calibration line");
  if (!(q.coal_radius_m >= 0)) throw InputError("--coal-radius: must be >= 0 m");
  std::vector<CalibrationVariant> variants = {{"baseline", "the scene as given", {}}};
  if (q.robustness) {
    const auto v = robustness_variants(load_scene(q.scene_path, q.sets));
    variants.insert(variants.end(), v.begin(), v.end());
  }
  // Every run's scene, loaded and validated before anything runs.
  std::vector<CalibrationPlanItem> plan = plan_calibration(q, variants);
  make_output_dir(q.dir);
  make_output_dir(join_path(q.dir, "runs"));
  const auto t0 = std::chrono::steady_clock::now();
  if (!q.sweep.quiet)
    std::cerr << "millsim calibrate: " << plan.size() << " runs, engine " << q.engine << ", " << q.sweep.jobs << " in parallel -> " << q.dir << std::endl;
  std::vector<SweepRun> sweep;
  for (auto& p : plan) sweep.push_back(std::move(p.sweep));
  // Runs of the same mill, charge and contact laws start from one settled bed (unless --own-beds).
  if (!q.report_only && !run_sweep(sweep, q.sweep, launch)) {
    std::cerr << sweep_interrupted_message("millsim calibrate") << std::endl;
    return kExitInterrupted;
  }
  read_sweep_summaries(sweep, "calibration");
  std::vector<CalibrationRun> runs;
  bool failed = false;
  for (size_t k = 0; k < plan.size(); ++k) {
    CalibrationRun c = plan[k].run;
    c.summary = *sweep[k].summary;
    c.wall_s = run_wall_s(sweep[k]);
    failed = failed || (!q.report_only && sweep[k].status != 0) || c.summary.flag("failed");
    runs.push_back(std::move(c));
  }
  CalibrationSettings st;
  st.scene = q.scene_path;
  st.engine = q.engine;
  st.coal_radius_m = q.coal_radius_m > 0 ? q.coal_radius_m : load_scene(q.scene_path, {}).coal.radius_m;
  st.overrides = q.sets;
  st.jobs = q.sweep.jobs;
  st.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (q.report_only) {
    st.wall_s = 0;
    for (const auto& c : runs) st.wall_s += c.wall_s;
  }
  const std::vector<std::string> verdict = write_calibration_report(q.dir, runs, variants, st);
  std::cout << "millsim calibrate: " << runs.size() << " runs; wrote " << join_path(q.dir, "report.md") << "\n";
  for (const auto& v : verdict) std::cout << "  " << v << "\n";
  if (failed) std::cerr << "millsim calibrate: a run failed or was stopped by a health check; see its log under " << join_path(q.dir, "runs") << "\n";
  return failed ? kExitRun : 0;
}

}  // namespace millsim
