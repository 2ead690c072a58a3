// millsim run SCENE [--engine bullet|dem] [--set k=v ...] [--stop-at S] --out DIR
// millsim run --resume DIR
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>

#include "app/cli_util.h"
#include "app/commands.h"
#include "io/checkpoint_file.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"
#include "util/format.h"

#ifdef MILLSIM_HAVE_RENDER
#include "render/snapshotter.h"
#endif

namespace millsim::app {

int cmd_run(int argc, char** argv) {
  const std::string cmdline = command_line(argc, argv);
  cxxopts::Options opts(argv[0],
                        "Run one scene: settle, rotate, measure. Writes DIR/summary.json, timeseries.csv, manifest.json\n"
                        "and what the scene's [outputs] ask for (frames, flights, profile, snapshots).");
  add_scene_option(opts);
  add_engine_option(opts, "engine: bullet or dem (default: the scene's engine.kind)", "");
  add_set_option(opts);
  add_out_option(opts);
  add_quiet_option(opts);
  opts.add_options()("resume", "continue the run whose checkpoint is DIR/checkpoint.msc to its run.duration_s, in DIR (no SCENE, --set, --engine or --out)",
                     cxxopts::value<std::string>())(
      "stop-at", "stop at this simulated time (s; settling is t < 0) as Ctrl-C would, leaving DIR/checkpoint.msc for --resume",
      cxxopts::value<double>())("h,help", "print this help");
  auto r = parse_or_throw(opts, argc, argv);
  if (handle_help(opts, r)) return 0;
  std::string out_dir, resume;
  Scene loaded;
  if (r.count("resume")) {
    for (const char* o : {"scene", "set", "engine", "out"})
      if (r.count(o))
        throw InputError(std::string("millsim run: --resume DIR continues the run as it was set up; allowed: no ") + (o == std::string("scene") ? "SCENE" : std::string("--") + o) +
                         " beside it");
    out_dir = r["resume"].as<std::string>();
    resume = join_path(out_dir, kCheckpointName);
    const CheckpointInfo info = read_checkpoint_info(resume);
    loaded = load_scene_text(info.scene_toml, info.scene_path.empty() ? info.scene_name : info.scene_path, {},
                             std::filesystem::path(info.scene_path).parent_path().string());
    loaded.source_path = info.scene_path;
  } else {
    const std::string path = scene_arg(r, "millsim run");
    out_dir = out_arg(r, "millsim run");
    std::vector<std::string> sets = set_args(r);
    const std::string engine = r["engine"].as<std::string>();
    if (!engine.empty()) sets.push_back(std::string("engine.kind=") + engine_kind_name(parse_engine(engine)));
    loaded = load_scene(path, sets);
  }
  const Scene scene = std::move(loaded);

  RunOptions ro;
  // Snapshots only when the scene asks for them: no [outputs.snapshots] section, no renderer.
#ifdef MILLSIM_HAVE_RENDER
  std::unique_ptr<render::Snapshotter> snapshotter;
  if (scene.outputs.snapshots.enabled) {
    snapshotter = std::make_unique<render::Snapshotter>();
    ro.extra_observers.push_back(snapshotter.get());
  }
#else
  if (scene.outputs.snapshots.enabled)
    throw InputError(scene.source_path +
                     ": outputs.snapshots: this millsim was built without the renderer; install libosmesa6-dev "
                     "and libpng-dev (Debian) and reconfigure with -DMILLSIM_RENDER=ON, or remove [outputs.snapshots]");
#endif
  ro.out_dir = out_dir;
  ro.progress = progress_line(r);
  ro.command_line = cmdline;
  ro.resume = resume;
  if (r.count("stop-at")) {
    ro.stop_at_s = r["stop-at"].as<double>();
    if (!std::isfinite(ro.stop_at_s)) throw InputError("millsim run: --stop-at: not a finite time; allowed: a simulated time in s");
  }
  install_interrupt_handler();
  const RunOutcome out = run_scene(scene, ro);
  const Measurements& j = out.summary;
  // Three significant digits: what the measurements resolve (summary.json keeps every digit).
  const auto num = [&](const char* name) { return format_significant(j.number(name), 3); };
  std::cout << "millsim run: " << scene.name << " (" << j.text("engine") << ", " << j.count("balls") << " balls, " << j.count("coal")
            << " coal, dt = " << num("dt_s") << " s)\n"
            << "  simulated " << num("simulated_s") << " s in " << num("wall_s") << " s wall (" << num("wall_s_per_simulated_s")
            << " wall s per simulated s, " << num("particle_steps_per_s") << " particle-steps/s)\n"
            << "  power " << num("power_W_per_m") << " W/m, " << num("power_kW_full_mill") << " kW for the full mill (Bond: " << num("bond_power_kW")
            << " kW); torque balance error " << num("torque_balance_rel_error") << "\n"
            << "  escaped " << j.count("escaped") << ", max overlap " << num("max_overlap_rel") << " of the radius; wrote " << ro.out_dir << "\n";
  if (!j.text("overlap_warning").empty()) std::cerr << "millsim run: warning: " << j.text("overlap_warning") << std::endl;
  if (out.failed) {
    std::cerr << "millsim run: stopped by a health check: " << out.failure << "\n  (outputs written and marked partial)" << std::endl;
    return kExitRun;
  }
  if (out.interrupted) {
    std::cerr << "millsim run: interrupted (" << (interrupt_signal() == SIGTERM ? "SIGTERM" : "SIGINT") << "); outputs written and marked partial"
              << std::endl;
    if (!out.checkpoint.empty()) std::cerr << "  continue with: millsim run --resume " << ro.out_dir << std::endl;
    return interrupted_exit_status();
  }
  if (out.stopped)
    std::cout << "  stopped at t = " << format_significant(j.number("stopped_at_s"), 4) << " s as asked; continue with: millsim run --resume "
              << ro.out_dir << "\n";
  return 0;
}

}  // namespace millsim::app
