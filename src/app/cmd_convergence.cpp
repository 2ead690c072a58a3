// millsim convergence SCENE [--engine bullet,dem] [--duration S] [--quick] [--reference-engine dem] --out DIR
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>

#include "app/cli_util.h"
#include "app/commands.h"
#include "charge/charge.h"
#include "engine/engine.h"
#include "io/checkpoint_file.h"
#include "run/run_reuse.h"
#include "run/convergence.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim::app {

int cmd_convergence(int argc, char** argv) {
  cxxopts::Options opts(argv[0],
                        "Error against run time: sweep each engine's accuracy knobs on one scene (Bullet: time step\n"
                        "1/250-1/10 000 s, solver iterations 10-50; DEM: time step fraction of the contact time,\n"
                        "contact time 4-0.25 ms), compare every run with the engine's finest (reference) run, and write\n"
                        "DIR/error_vs_runtime.csv, noise.csv, runs.csv, error_vs_runtime.png and report.md.");
  add_scene_option(opts);
  add_engine_option(opts, "engines, comma-separated: bullet, dem", "bullet,dem");
  opts.add_options()("duration", "rotation time of every run, s (0 = the scene's run.duration_s)", cxxopts::value<double>()->default_value("0"));
  add_set_option(opts, "override a scene key in every run, section.key=value (repeatable)");
  opts.add_options()("quick", "two values per knob and a coarser reference (for tests)")(
      "reference-engine", "judge every engine against this engine's reference run (bullet or dem; default: each its own)",
      cxxopts::value<std::string>()->default_value(""))(
      "restart", "run every setting from the start (by default a run DIR/runs holds for the same scene is kept if finished, resumed if it left a checkpoint)");
  add_out_option(opts);
  add_quiet_option(opts);
  add_bed_option(opts);
  opts.add_options()("h,help", "print this help");
  auto r = parse_or_throw(opts, argc, argv);
  if (handle_help(opts, r)) return 0;
  const std::string path = scene_arg(r, "millsim convergence", "scenes/lab/lab_mill.toml");
  const std::string out_dir = out_arg(r, "millsim convergence");
  const std::vector<EngineKind> engines = parse_engine_list(r["engine"].as<std::string>());
  const std::string ref_engine = r["reference-engine"].as<std::string>();
  if (!ref_engine.empty()) {
    const EngineKind ref = parse_engine(ref_engine, "--reference-engine");
    if (std::find(engines.begin(), engines.end(), ref) == engines.end())
      throw InputError("--reference-engine: " + ref_engine + " is not in --engine; allowed: one of the swept engines");
  }
  const double duration = r["duration"].as<double>();
  if (!(duration >= 0)) throw InputError("--duration: must be >= 0 s");
  std::vector<std::string> user = set_args(r);
  user.push_back("outputs.tracker=true");
  user.push_back("outputs.profile=true");
  if (duration > 0) user.push_back("run.duration_s=" + std::to_string(duration));

  // Every scene of the sweep is loaded and validated before the first run.
  std::vector<std::pair<ConvergenceSetting, Scene>> plan;
  std::vector<std::vector<std::string>> plan_sets;  // each scene's overrides
  for (EngineKind e : engines) {
    std::vector<std::string> base_sets = user;
    base_sets.push_back(std::string("engine.kind=") + engine_kind_name(e));
    const Scene base = load_scene(path, base_sets);
    for (const auto& s : convergence_settings(e, r.count("quick") > 0, base)) {
      // An engine judged against another engine's reference needs no reference of its own.
      const bool own_ref = ref_engine.empty() || ref_engine == engine_kind_name(e);
      if (!own_ref && (s.knob == "reference" || s.knob == "reference_check")) continue;
      std::vector<std::string> sets = user;
      sets.push_back(std::string("engine.kind=") + engine_kind_name(e));
      for (const auto& x : s.sets) sets.push_back(x);
      plan.emplace_back(s, load_scene(path, sets));
      plan_sets.push_back(sets);
      check_engine(plan.back().second, build_charge(plan.back().second));
    }
  }
  const std::string& dir = out_dir;
  make_output_dir(dir);
  make_output_dir(join_path(dir, "runs"));
  install_interrupt_handler();
  std::vector<ConvergenceRun> runs;
  const bool restart = r.count("restart") > 0;
  // Every run of the sweep starts from one settled bed (unless --own-beds): the knobs act on the rotating
  // charge, and the settling is paid once instead of once per run.
  for (size_t k = 0; k < plan.size(); ++k) {
    const std::vector<std::string> sets = sets_with_shared_bed(r, plan[k].second, plan_sets[k], dir);
    if (sets.size() != plan_sets[k].size()) plan[k].second = load_scene(path, sets);
  }
  for (const auto& [setting, scene] : plan) {
    // Each run in its own folder, so that an interrupted sweep resumes where it stopped (run/run_reuse.h).
    const std::string label = setting.engine + "_" + setting.knob + "_" + std::to_string(setting.value);
    const std::string run_dir = join_path(join_path(dir, "runs"), label);
    std::string why = "--restart";
    const RunReuse reuse = restart ? RunReuse::Start : run_reuse(run_dir, scene.resolved_toml, &why);
    if (!quiet(r)) std::cerr << "convergence: " << setting.engine << " " << setting.knob << " = " << setting.value << " ..." << std::flush;
    if (reuse == RunReuse::Keep) {
      Measurements m = read_summary(join_path(run_dir, "summary.json"));
      const double wall = m.has("wall_s") ? m.number("wall_s") : 0.0;
      runs.push_back({setting, std::move(m), wall});
      if (!quiet(r)) std::cerr << " kept (" << why << ", " << wall << " s wall then)" << std::endl;
      continue;
    }
    if (reuse == RunReuse::Start) std::filesystem::remove_all(run_dir);
    RunOptions ro;
    ro.out_dir = run_dir;
    if (reuse == RunReuse::Resume) ro.resume = join_path(run_dir, kCheckpointName);
    const RunOutcome out = run_scene(scene, ro);
    if (out.interrupted) {
      std::cerr << "\nconvergence: interrupted; the run left a checkpoint: the same command resumes it (finished runs are kept)" << std::endl;
      return interrupted_exit_status();
    }
    // The wall time of the whole run (all its segments when resumed), as the summary counts it.
    const double wall = out.summary.number("wall_s");
    runs.push_back({setting, out.summary, wall});
    if (!quiet(r))
      std::cerr << " " << wall << " s wall" << (reuse == RunReuse::Resume ? " (resumed)" : "")
                << (out.failed ? " (stopped by a health check: " + out.failure.substr(0, 80) + ")" : "") << std::endl;
  }
  std::cout << write_convergence_outputs(dir, plan.front().second.name, runs, ref_engine);
  std::cout << "wrote " << dir << "/error_vs_runtime.csv, noise.csv, runs.csv, report.md" << std::endl;
  return 0;
}

}  // namespace millsim::app
