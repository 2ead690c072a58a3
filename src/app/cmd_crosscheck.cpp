// millsim crosscheck SCENE [--set k=v ...] --out DIR
// The same scene and seed through Bullet and the spring-dashpot engine, one after the other (so each
// wall time is measured on a quiet machine), then DIR/crosscheck.csv and a table on stdout.
#include <iostream>

#include "app/cli_util.h"
#include "app/commands.h"
#include "charge/charge.h"
#include "engine/engine.h"
#include "run/crosscheck.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim::app {

int cmd_crosscheck(int argc, char** argv) {
  const std::string cmdline = command_line(argc, argv);
  cxxopts::Options opts(argv[0],
                        "Run one scene with both engines (same seed, same charge) and compare power, torque balance,\n"
                        "shoulder, toe, centre-of-mass angle, detachment angle, theta_B, impact speed and wall time.\n"
                        "Writes DIR/crosscheck.csv, DIR/bullet/ and DIR/dem/ (each a full run directory). The exit\n"
                        "status is 0 when every judged metric is within its tolerance, 3 otherwise.");
  add_scene_option(opts);
  add_set_option(opts, "override a scene key for both engines, section.key=value (repeatable)");
  add_out_option(opts);
  add_quiet_option(opts);
  add_bed_option(opts);
  opts.add_options()("h,help", "print this help");
  auto r = parse_or_throw(opts, argc, argv);
  if (handle_help(opts, r)) return 0;
  const std::string path = scene_arg(r, "millsim crosscheck");
  const std::string out_dir = out_arg(r, "millsim crosscheck");
  std::vector<std::string> sets = set_args(r);
  sets.push_back("outputs.tracker=true");
  sets.push_back("outputs.profile=true");
  // Both scenes are loaded and validated (including the DEM's time-step limit) before anything runs.
  auto with = [&](const char* kind) {
    auto s = sets;
    s.push_back(std::string("engine.kind=") + kind);
    return load_scene(path, s);
  };
  {
    const Scene b = with("bullet"), d = with("dem");
    check_engine(b, build_charge(b));
    check_engine(d, build_charge(d));
  }
  const std::string& dir = out_dir;
  make_output_dir(dir);
  install_interrupt_handler();
  // Both engines start from one settled bed (unless --own-beds): the comparison is then of the rotating
  // charge alone, and the settling is paid once.
  sets = sets_with_shared_bed(r, with("dem"), sets, dir);
  const Scene bullet_scene = with("bullet"), dem_scene = with("dem");

  Measurements summaries[2];
  const Scene* scenes[2] = {&bullet_scene, &dem_scene};
  const char* names[2] = {"bullet", "dem"};
  for (int k = 0; k < 2; ++k) {
    RunOptions ro;
    ro.out_dir = join_path(dir, names[k]);
    make_output_dir(ro.out_dir);
    ro.progress = progress_line(r);
    ro.command_line = cmdline;
    if (!quiet(r)) std::cerr << "crosscheck: " << names[k] << " ..." << std::endl;
    const RunOutcome out = run_scene(*scenes[k], ro);
    if (out.failed) throw RunError("crosscheck: the " + std::string(names[k]) + " run was stopped by a health check: " + out.failure);
    if (out.interrupted) throw RunError("crosscheck: interrupted during the " + std::string(names[k]) + " run; no crosscheck.csv written");
    summaries[k] = out.summary;
  }
  const auto rows = compare_summaries(summaries[0], summaries[1]);
  write_file_atomic(join_path(dir, "crosscheck.csv"), crosscheck_csv(rows));
  std::cout << "millsim crosscheck: " << bullet_scene.name << " (" << summaries[0].count("balls") << " balls, " << summaries[0].count("coal")
            << " coal; dt bullet " << summaries[0].number("dt_s") << " s, dem " << summaries[1].number("dt_s") << " s)\n"
            << crosscheck_table(rows);
  const int failed = crosscheck_failures(rows);
  std::cout << "wrote " << join_path(dir, "crosscheck.csv") << "; " << failed << " metric(s) outside tolerance\n";
  return failed ? kExitRun : 0;
}

}  // namespace millsim::app
