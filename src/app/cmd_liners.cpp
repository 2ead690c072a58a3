// millsim liners [SCENE] --out DIR [--engine dem|bullet] [--duration S] [--jobs N] [--set k=v ...]
// The paper's 0 % mill over a table of liners and wall contacts (run/liner_study.h), judged against what the
// paper says about its charge; writes DIR/liners.csv, liners.md, liners.png and a run folder per liner.
#include "app/cli_util.h"
#include "app/commands.h"
#include "report/liner_sweep.h"

namespace millsim::app {

int cmd_liners(int argc, char** argv) {
  cxxopts::Options opts(argv[0],
                        "Liner study: run the paper's 0 % mill (default scenes/paper/fill0.toml) with each liner and wall contact of\n"
                        "the table (bare faceted shell at wall friction 0.5, 0.8, 1.0 with and without rolling resistance; 36 and 72\n"
                        "shallow bars; the 24 bars of 6 x 8 cm; three wave liners) and judge each against the paper's statements about its charge\n"
                        "(cataracting, detachment at the theory's angle, ball C riding the wall, industrial power).\n"
                        "Writes DIR/liners.csv, liners.md, liners.png and DIR/runs/<liner>/.");
  opts.add_options()("scene", "the 0 % scene", cxxopts::value<std::string>()->default_value(scenes_dir() + "/paper/fill0.toml"));
  add_out_option(opts, "output directory", "out/liners");
  add_engine_option(opts, "engine: bullet or dem", "dem");
  opts.add_options()("duration", "rotation time of every run, s", cxxopts::value<double>()->default_value("4"))(
      "jobs", "runs in parallel (0 = one per core)", cxxopts::value<int>()->default_value("0"))(
      "report-only", "do not run: rewrite the table and figure from the runs already in DIR/runs")(
      "restart", "run every liner from the start (by default finished runs are kept, interrupted ones resumed)");
  add_bed_option(opts);
  add_set_option(opts, "override a scene key in every run, section.key=value (repeatable)");
  add_quiet_option(opts);
  opts.parse_positional({"scene"});
  opts.positional_help("[SCENE]");
  cxxopts::ParseResult r;
  if (!parse_command(opts, argc, argv, r)) return 0;
  LinerSweepRequest q;
  q.scene_path = resolve_scene_path(r["scene"].as<std::string>());
  q.dir = out_arg(r, "millsim liners");
  q.engine = engine_kind_name(parse_engine(r["engine"].as<std::string>()));
  q.duration_s = r["duration"].as<double>();
  q.sweep = sweep_args(r, q.dir, jobs_arg(r));
  q.sets = set_args(r);
  q.report_only = r.count("report-only") > 0;
  return run_liner_sweep(q);
}

}  // namespace millsim::app
