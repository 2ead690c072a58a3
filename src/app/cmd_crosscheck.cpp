// millsim crosscheck SCENE [--set k=v ...] [--extend-until-resolved [--max-duration S]] --out DIR
// The same scene and seed through Bullet and the spring-dashpot engine, one after the other (so each
// wall time is measured on a quiet machine), then DIR/crosscheck.csv and a table on stdout.
#include "app/cli_util.h"
#include "app/commands.h"
#include "run/crosscheck_sweep.h"

namespace millsim::app {

int cmd_crosscheck(int argc, char** argv) {
  const std::string cmdline = command_line(argc, argv);
  cxxopts::Options opts(argv[0],
                        "Run one scene with both engines (same seed, same charge) and compare power, torque balance,\n"
                        "shoulder, toe, centre-of-mass angle, detachment angle, theta_B, impact speed and wall time.\n"
                        "Writes DIR/crosscheck.csv, DIR/bullet/ and DIR/dem/ (each a full run directory). A difference\n"
                        "passes when its 95 % interval (1.96 standard errors each side) lies within the tolerance, fails\n"
                        "when it lies beyond it, and is not resolved when it straddles it. The exit status is 0 when every\n"
                        "judged metric passes, 3 when one fails, 4 when none fails but one is not resolved.");
  add_scene_option(opts);
  add_set_option(opts, "override a scene key for both engines, section.key=value (repeatable)");
  add_out_option(opts);
  add_quiet_option(opts);
  add_bed_option(opts);
  opts.add_options()("extend-until-resolved",
                     "while a metric is not resolved, run both engines again for longer (from the same bed and seed), up to --max-duration")(
      "max-duration", "the longest run.duration_s --extend-until-resolved goes to, s (0 = 4 x the scene's run.duration_s)",
      cxxopts::value<double>()->default_value("0"));
  cxxopts::ParseResult r;
  if (!parse_command(opts, argc, argv, r)) return 0;
  CrosscheckRequest q;
  q.scene_path = scene_arg(r, "millsim crosscheck");
  q.dir = out_arg(r, "millsim crosscheck");
  q.sets = set_args(r);
  q.sweep = sweep_args(r, q.dir);
  q.progress = progress_line(r);
  q.command_line = cmdline;
  q.extend = r.count("extend-until-resolved") > 0;
  q.max_duration_s = r["max-duration"].as<double>();
  return run_crosscheck(q);
}

}  // namespace millsim::app
