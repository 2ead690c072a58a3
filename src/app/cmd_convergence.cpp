// millsim convergence SCENE [--engine bullet,dem] [--duration S] [--quick] [--reference-engine dem] --out DIR
#include "app/cli_util.h"
#include "app/commands.h"
#include "run/convergence_sweep.h"

namespace millsim::app {

int cmd_convergence(int argc, char** argv) {
  cxxopts::Options opts(argv[0],
                        "Error against run time: sweep each engine's accuracy knobs on one scene (Bullet: time step\n"
                        "1/250-1/10 000 s, solver iterations 10-50; DEM: time step fraction of the contact time,\n"
                        "contact time 4-0.25 ms), compare every run with the engine's finest (reference) run, and write\n"
                        "DIR/error_vs_runtime.csv, noise.csv, runs.csv, error_vs_runtime.png and report.md. Each error\n"
                        "passes, fails or is not resolved (its 95 % interval straddles the acceptance: a longer --duration\n"
                        "may resolve it).");
  add_scene_option(opts);
  add_engine_option(opts, "engines, comma-separated: bullet, dem", "bullet,dem");
  opts.add_options()("duration", "rotation time of every run, s (0 = the scene's run.duration_s)", cxxopts::value<double>()->default_value("0"));
  add_set_option(opts, "override a scene key in every run, section.key=value (repeatable)");
  opts.add_options()("quick", "two values per knob and a coarser reference (for tests)")(
      "reference-engine", "judge every engine against this engine's reference run (bullet or dem; default: each its own)",
      cxxopts::value<std::string>())(
      "restart", "run every setting from the start (by default a run DIR/runs holds for the same scene is kept if finished, resumed if it left a checkpoint)");
  add_out_option(opts);
  add_quiet_option(opts);
  add_bed_option(opts);
  cxxopts::ParseResult r;
  if (!parse_command(opts, argc, argv, r)) return 0;
  ConvergenceRequest q;
  q.scene_path = scene_arg(r, "millsim convergence", "scenes/lab/lab_mill.toml");
  q.dir = out_arg(r, "millsim convergence");
  q.engines = parse_engine_list(r["engine"].as<std::string>());
  q.reference_engine = text_arg(r, "reference-engine");
  if (!q.reference_engine.empty()) parse_engine(q.reference_engine, "--reference-engine");
  q.duration_s = r["duration"].as<double>();
  q.quick = r.count("quick") > 0;
  q.sets = set_args(r);
  q.sweep = sweep_args(r, q.dir);
  return run_convergence(q);
}

}  // namespace millsim::app
