#include "run/convergence_sweep.h"

#include <algorithm>
#include <iostream>
#include <map>
#include <memory>

#include "charge/charge.h"
#include "engine/engine.h"
#include "scene/scene_loader.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim {
namespace {

/// The sweep's progress lines: "convergence: ENGINE KNOB = VALUE ..." and, on the same line, what came of it.
class ConvergenceProgress final : public SweepProgress {
 public:
  explicit ConvergenceProgress(const std::vector<std::pair<ConvergenceSetting, SweepRun>>& plan) {
    for (const auto& [setting, run] : plan) settings_[run.name] = setting;
  }
  void started(const SweepRun& run, const std::string&) override {
    const ConvergenceSetting& s = settings_.at(run.name);
    std::cerr << "convergence: " << s.engine << " " << s.knob << " = " << s.value << " ..." << std::flush;
  }
  void kept(const SweepRun& run, const std::string& why) override {
    started(run, why);
    std::cerr << " kept (" << why << ", " << wall_s(*run.summary) << " s wall then)" << std::endl;
  }
  void ended(const SweepRun& run, bool interrupted, const std::string&) override {
    if (interrupted) return;
    const Measurements& m = *run.summary;
    std::cerr << " " << wall_s(m) << " s wall" << (run.reuse == RunReuse::Resume ? " (resumed)" : "")
              << (m.flag("failed") ? " (stopped by a health check: " + m.text("failure").substr(0, 80) + ")" : "") << std::endl;
  }
  /// The wall time of the whole run (all its segments when resumed), as the summary counts it. s
  static double wall_s(const Measurements& m) { return m.has("wall_s") ? m.number("wall_s") : 0.0; }

 private:
  std::map<std::string, ConvergenceSetting> settings_;
};

}  // namespace

std::vector<std::pair<ConvergenceSetting, SweepRun>> plan_convergence(const ConvergenceRequest& q) {
  std::vector<std::string> user = q.sets;
  user.push_back("outputs.tracker=true");
  user.push_back("outputs.profile=true");
  if (q.duration_s > 0) user.push_back("run.duration_s=" + std::to_string(q.duration_s));
  std::vector<std::pair<ConvergenceSetting, SweepRun>> plan;
  for (EngineKind e : q.engines) {
    std::vector<std::string> base_sets = user;
    base_sets.push_back(std::string("engine.kind=") + engine_kind_name(e));
    const Scene base = load_scene(q.scene_path, base_sets);
    for (const auto& s : convergence_settings(e, q.quick, base)) {
      // An engine judged against another engine's reference needs no reference of its own.
      const bool own_ref = q.reference_engine.empty() || q.reference_engine == engine_kind_name(e);
      if (!own_ref && (s.knob == "reference" || s.knob == "reference_check")) continue;
      std::vector<std::string> sets = base_sets;
      for (const auto& x : s.sets) sets.push_back(x);
      const std::string label = s.engine + "_" + s.knob + "_" + std::to_string(s.value);
      SweepRun run = make_sweep_run(label, q.scene_path, sets, join_path(join_path(q.dir, "runs"), label));
      run.cost = 0;  // one at a time, in the settings' order
      check_engine(run.scene, build_charge(run.scene));
      plan.emplace_back(s, std::move(run));
    }
  }
  return plan;
}

int run_convergence(const ConvergenceRequest& q, const RunLauncher& launch) {
  const auto& ref = q.reference_engine;
  if (!ref.empty() && std::none_of(q.engines.begin(), q.engines.end(), [&](EngineKind e) { return ref == engine_kind_name(e); }))
    throw InputError("--reference-engine: " + ref + " is not in --engine; allowed: one of the swept engines");
  if (!(q.duration_s >= 0)) throw InputError("--duration: must be >= 0 s");
  // Every scene of the sweep is loaded and validated before the first run.
  auto plan = plan_convergence(q);
  make_output_dir(q.dir);
  make_output_dir(join_path(q.dir, "runs"));
  install_interrupt_handler();
  std::vector<SweepRun> sweep;
  for (const auto& p : plan) sweep.push_back(p.second);
  // Every run of the sweep starts from one settled bed (unless --own-beds): the knobs act on the rotating
  // charge, and the settling is paid once instead of once per run.
  SweepOptions o = q.sweep;
  o.jobs = 1;
  o.progress = std::make_shared<ConvergenceProgress>(plan);
  if (!run_sweep(sweep, o, launch)) {
    std::cerr << "\nconvergence: interrupted; the run left a checkpoint: the same command resumes it (finished runs are kept)" << std::endl;
    return interrupted_exit_status();
  }
  read_sweep_summaries(sweep, "convergence");
  std::vector<ConvergenceRun> runs;
  for (size_t k = 0; k < plan.size(); ++k) {
    const Measurements& m = *sweep[k].summary;
    runs.push_back({plan[k].first, m, ConvergenceProgress::wall_s(m)});
  }
  std::cout << write_convergence_outputs(q.dir, sweep.front().scene.name, runs, ref);
  std::cout << "wrote " << q.dir << "/error_vs_runtime.csv, noise.csv, runs.csv, report.md" << std::endl;
  return 0;
}

}  // namespace millsim
