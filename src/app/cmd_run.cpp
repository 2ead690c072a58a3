// millsim run SCENE [--engine bullet|dem] [--set k=v ...] --out DIR
#include <csignal>
#include <iostream>

#include "app/cli_util.h"
#include "app/commands.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"
#include "util/progress.h"

#ifdef MILLSIM_HAVE_RENDER
#include "render/snapshotter.h"
#endif

namespace millsim::app {

int cmd_run(int argc, char** argv) {
  std::string cmdline;
  for (int i = 0; i < argc; ++i) cmdline += (i ? " " : "") + std::string(argv[i]);
  cxxopts::Options opts(argv[0], "Run one scene: settle, rotate, measure. Writes DIR/summary.json, timeseries.csv, manifest.json\n"
                                 "and what the scene's [outputs] ask for (frames, flights, profile, snapshots).");
  opts.add_options()
      ("scene", "scene file", cxxopts::value<std::string>())
      ("engine", "engine: bullet or dem (default: the scene's engine.kind)", cxxopts::value<std::string>()->default_value(""))
      ("set", "override a scene key, section.key=value (repeatable)", cxxopts::value<std::vector<std::string>>())
      ("out", "output directory", cxxopts::value<std::string>())
      ("quiet", "no progress line even on a terminal")
      ("h,help", "print this help");
  opts.parse_positional({"scene"});
  opts.positional_help("SCENE");
  auto r = parse_or_throw(opts, argc, argv);
  if (handle_help(opts, r)) return 0;
  if (!r.count("scene")) throw InputError("millsim run: no SCENE given; allowed: a scene file such as scenes/paper/fill0.toml");
  const std::string out_dir = required_out(r, "millsim run");
  std::vector<std::string> sets;
  if (r.count("set")) sets = r["set"].as<std::vector<std::string>>();
  const std::string engine = r["engine"].as<std::string>();
  if (!engine.empty()) {
    if (engine != "bullet" && engine != "dem") throw InputError("--engine: '" + engine + "' is not allowed; allowed: bullet, dem");
    sets.push_back("engine.kind=" + engine);
  }
  const Scene scene = load_scene(resolve_scene_path(r["scene"].as<std::string>()), sets);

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
    throw InputError(scene.source_path + ": outputs.snapshots: this millsim was built without the renderer; install libosmesa6-dev "
                     "and libpng-dev (Debian) and reconfigure with -DMILLSIM_RENDER=ON, or remove [outputs.snapshots]");
#endif
  ro.out_dir = out_dir;
  ro.progress = !r.count("quiet") && ProgressBar::stderr_is_terminal();
  ro.command_line = cmdline;
  install_interrupt_handler();
  const RunOutcome out = run_scene(scene, ro);
  const Measurements& j = out.summary;
  std::cout << "millsim run: " << scene.name << " (" << j.text("engine") << ", " << j.count("balls") << " balls, " << j.count("coal")
            << " coal, dt = " << j.number("dt_s") << " s)\n"
            << "  simulated " << j.number("simulated_s") << " s in " << j.number("wall_s") << " s wall (" << j.number("wall_s_per_simulated_s")
            << " wall s per simulated s, " << j.number("particle_steps_per_s") << " particle-steps/s)\n"
            << "  power " << j.number("power_W_per_m") << " W/m, " << j.number("power_kW_full_mill") << " kW for the full mill (Bond: "
            << j.number("bond_power_kW") << " kW); torque balance error " << j.number("torque_balance_rel_error") << "\n"
            << "  escaped " << j.count("escaped") << ", max overlap " << j.number("max_overlap_rel") << " of the radius; wrote " << ro.out_dir << "\n";
  if (out.failed) {
    std::cerr << "millsim run: stopped by a health check: " << out.failure << "\n  (outputs written and marked partial)" << std::endl;
    return kExitRun;
  }
  if (out.interrupted) {
    std::cerr << "millsim run: interrupted (" << (interrupt_signal() == SIGTERM ? "SIGTERM" : "SIGINT")
              << "); outputs written and marked partial" << std::endl;
    return interrupted_exit_status();
  }
  return 0;
}

}  // namespace millsim::app
