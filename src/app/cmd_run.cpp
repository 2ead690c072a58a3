// millsim run SCENE [--engine bullet|dem] [--set k=v ...] --out DIR
#include <csignal>
#include <iostream>

#include "app/cli_util.h"
#include "app/commands.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"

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
  opts.add_options()("h,help", "print this help");
  auto r = parse_or_throw(opts, argc, argv);
  if (handle_help(opts, r)) return 0;
  const std::string path = scene_arg(r, "millsim run");
  const std::string out_dir = out_arg(r, "millsim run");
  std::vector<std::string> sets = set_args(r);
  const std::string engine = r["engine"].as<std::string>();
  if (!engine.empty()) sets.push_back(std::string("engine.kind=") + engine_kind_name(parse_engine(engine)));
  const Scene scene = load_scene(path, sets);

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
  install_interrupt_handler();
  const RunOutcome out = run_scene(scene, ro);
  const Measurements& j = out.summary;
  std::cout << "millsim run: " << scene.name << " (" << j.text("engine") << ", " << j.count("balls") << " balls, " << j.count("coal")
            << " coal, dt = " << j.number("dt_s") << " s)\n"
            << "  simulated " << j.number("simulated_s") << " s in " << j.number("wall_s") << " s wall (" << j.number("wall_s_per_simulated_s")
            << " wall s per simulated s, " << j.number("particle_steps_per_s") << " particle-steps/s)\n"
            << "  power " << j.number("power_W_per_m") << " W/m, " << j.number("power_kW_full_mill")
            << " kW for the full mill (Bond: " << j.number("bond_power_kW") << " kW); torque balance error " << j.number("torque_balance_rel_error")
            << "\n"
            << "  escaped " << j.count("escaped") << ", max overlap " << j.number("max_overlap_rel") << " of the radius; wrote " << ro.out_dir
            << "\n";
  if (out.failed) {
    std::cerr << "millsim run: stopped by a health check: " << out.failure << "\n  (outputs written and marked partial)" << std::endl;
    return kExitRun;
  }
  if (out.interrupted) {
    std::cerr << "millsim run: interrupted (" << (interrupt_signal() == SIGTERM ? "SIGTERM" : "SIGINT") << "); outputs written and marked partial"
              << std::endl;
    return interrupted_exit_status();
  }
  return 0;
}

}  // namespace millsim::app
