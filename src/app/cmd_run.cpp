// millsim run SCENE [--engine bullet|dem] [--set k=v ...] [--stop-at S] --out DIR
// millsim run --resume DIR
#include <cmath>
#include <iostream>
#include <memory>

#include "app/cli_util.h"
#include "app/commands.h"
#include "io/checkpoint_file.h"
#include "report/run_report.h"
#include "run/run_resume.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"
#include "util/format.h"
#include "util/output.h"

#ifdef MILLSIM_HAVE_RENDER
#include "render/snapshotter.h"
#endif

namespace millsim::app {
namespace {

/// The scene to run and its output directory: the checkpointed run's (--resume DIR, nothing else beside
/// it; `resume` set to its checkpoint) or SCENE with --set and --engine applied, into --out.
Scene scene_to_run(const cxxopts::ParseResult& r, RunOptions& ro) {
  if (r.count("resume")) {
    for (const char* o : {"scene", "set", "engine", "out"})
      if (r.count(o))
        throw InputError(std::string("millsim run: --resume DIR continues the run as it was set up; allowed: no ") +
                         (o == std::string("scene") ? "SCENE" : std::string("--") + o) + " beside it");
    ro.out_dir = r["resume"].as<std::string>();
    ro.resume = join_path(ro.out_dir, kCheckpointName);
    return scene_of_checkpoint(ro.resume);
  }
  const std::string path = scene_arg(r, "millsim run");
  ro.out_dir = out_arg(r, "millsim run");
  std::vector<std::string> sets = set_args(r);
  const std::string engine = text_arg(r, "engine");
  if (!engine.empty()) sets.push_back(std::string("engine.kind=") + engine_kind_name(parse_engine(engine)));
  return load_scene(path, sets);
}

/// The snapshot observer when the scene asks for snapshots ([outputs.snapshots]), else none; refused when
/// this millsim was built without the renderer.
std::unique_ptr<Observer> snapshotter_for(const Scene& scene) {
  if (!scene.outputs.snapshots.enabled) return nullptr;
#ifdef MILLSIM_HAVE_RENDER
  return std::make_unique<render::Snapshotter>();
#else
  throw InputError(scene.source_path +
                   ": outputs.snapshots: this millsim was built without the renderer; install libosmesa6-dev "
                   "and libpng-dev (Debian) and reconfigure with -DMILLSIM_RENDER=ON, or remove [outputs.snapshots]");
#endif
}

}  // namespace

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
      cxxopts::value<double>());
  cxxopts::ParseResult r;
  if (!parse_command(opts, argc, argv, r)) return 0;
  RunOptions ro;
  const Scene scene = scene_to_run(r, ro);
  const std::unique_ptr<Observer> snapshotter = snapshotter_for(scene);
  if (snapshotter) ro.extra_observers.push_back(snapshotter.get());
  ro.progress = progress_line(r);
  ro.command_line = cmdline;
  if (r.count("stop-at")) {
    ro.stop_at_s = r["stop-at"].as<double>();
    if (!std::isfinite(ro.stop_at_s)) throw InputError("millsim run: --stop-at: not a finite time; allowed: a simulated time in s");
  }
  // At or above critical speed the outermost balls are held to the shell all the way round: a run its user
  // may not have meant, and one Bond's formula gives no power for (theory/empirical_power.h). Said before it runs.
  if (const double cs = scene.speed_fraction_critical(); cs >= 1)
    std::cerr << "millsim run: warning: the drum turns at " << format_significant(cs, 3)
              << " of critical speed: the outermost balls ride the shell all the way round (no detachment, no landing point B), and "
                 "Bond's empirical power is not given (null in summary.json)"
              << std::endl;
  install_interrupt_handler();
  return report_run(scene.name, run_scene(scene, ro), ro.out_dir, std::cout, std::cerr);
}

}  // namespace millsim::app
