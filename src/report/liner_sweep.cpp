#include "report/liner_sweep.h"

#include <algorithm>
#include <iostream>

#include "report/study_report.h"
#include "run/interrupt.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim {

std::vector<SweepRun> plan_liner_sweep(const LinerSweepRequest& q) {
  std::vector<SweepRun> runs;
  const int jobs = q.sweep.jobs;
  for (const LinerVariant& v : liner_variants()) {
    std::vector<std::string> sets = {"outputs.tracker=true", "outputs.profile=true", "outputs.shell_impacts=true", "engine.kind=" + q.engine,
                                     "run.duration_s=" + std::to_string(q.duration_s)};
    sets.insert(sets.end(), v.sets.begin(), v.sets.end());
    sets.insert(sets.end(), q.sets.begin(), q.sets.end());
    for (const auto& t : sweep_thread_sets(q.engine, jobs)) sets.push_back(t);
    SweepRun j = make_sweep_run(v.name, q.scene_path, sets, join_path(join_path(q.dir, "runs"), v.name));
    if (j.scene.coal.present && j.scene.coal.fill_fraction > 0)
      throw InputError(q.scene_path + ": the liner study runs the empty mill (fill 0 %); allowed: a scene without coal, such as scenes/paper/fill0.toml");
    j.cost = 0;  // the table's order
    runs.push_back(std::move(j));
  }
  return runs;
}

int run_liner_sweep(const LinerSweepRequest& q, const RunLauncher& launch) {
  if (!(q.duration_s > 0)) throw InputError("millsim liners: --duration: must be > 0 s");
  // Every liner's scene, loaded and validated before anything runs.
  std::vector<SweepRun> runs = plan_liner_sweep(q);
  make_output_dir(q.dir);
  make_output_dir(join_path(q.dir, "runs"));
  if (!q.sweep.quiet)
    std::cerr << "millsim liners: " << runs.size() << " liners, engine " << q.engine << ", " << q.duration_s << " s each, " << q.sweep.jobs
              << " in parallel -> " << q.dir << std::endl;
  if (!q.report_only && !run_sweep(runs, q.sweep, launch)) {
    std::cerr << "millsim liners: interrupted; the stopped runs left checkpoints: the same command resumes them" << std::endl;
    return interrupted_exit_status();
  }
  read_sweep_summaries(runs, "liner");
  std::vector<LinerResult> results;
  bool failed = false;
  const std::vector<LinerVariant> variants = liner_variants();
  for (size_t k = 0; k < runs.size(); ++k) {
    LinerResult res;
    res.variant = variants[k];
    res.scene = runs[k].scene;
    res.summary = *runs[k].summary;
    res.wall_s = res.summary.has("wall_s") ? res.summary.number("wall_s") : 0.0;
    res.ball_c = read_first_flight(join_path(runs[k].out_dir, "flights.csv"), int(res.summary.count("ball_C", -1)), res.scene.run.startup_s);
    failed = failed || res.summary.flag("failed") || (!q.report_only && runs[k].status != 0);
    judge_liner(res);
    results.push_back(std::move(res));
  }
  const std::vector<std::string> best = write_liner_report(q.dir, results, q.engine);
  std::cout << "millsim liners: " << results.size() << " liners; wrote " << join_path(q.dir, "liners.md") << "\n  meet all four statements: ";
  if (best.empty()) std::cout << "none";
  for (size_t i = 0; i < best.size(); ++i) std::cout << (i ? ", " : "") << best[i];
  std::cout << "\n";
  return failed ? kExitRun : 0;
}

}  // namespace millsim
