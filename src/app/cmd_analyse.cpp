// millsim analyse liggghts DIR --out OUT: a finished LIGGGHTS case (millsim export liggghts) read back
// into frames and run through the observers of millsim run (health, power, tracker, profile, impact map,
// frames and snapshots as the scene asks), writing the same summary.json and CSV files.
#include <iostream>

#include "app/cli_util.h"
#include "app/commands.h"
#include "liggghts/liggghts_case.h"
#include "liggghts/liggghts_replay.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"
#include "util/format.h"
#include "util/output.h"

namespace millsim::app {
namespace {

/// Adds the LIGGGHTS run's own facts to the summary.
class CaseFacts final : public Observer {
 public:
  CaseFacts(nlohmann::json manifest, double loop_s) : m_(std::move(manifest)), loop_s_(loop_s) {}
  void observe(const Frame&) override {}
  void finish(Measurements& j, bool) override {
    // read_liggghts_manifest has checked these fields' types.
    const double dt = m_["dt_s"].get<double>(), steps = m_["total_steps"].get<double>();
    j.put_number("liggghts_dt_s", dt);
    j.put_count("liggghts_steps", m_["total_steps"].get<std::int64_t>());
    j.put_count("liggghts_ranks", m_.value("ranks", 1));
    j.put_number("liggghts_wall_s", loop_s_);
    const double sim = steps * dt;
    j.put_number("liggghts_wall_s_per_simulated_s", sim > 0 ? loop_s_ / sim : 0.0);
    j.put_number("liggghts_particle_steps_per_s", loop_s_ > 0 ? steps * m_["particles"].get<double>() / loop_s_ : 0.0);
  }

 private:
  nlohmann::json m_;
  double loop_s_;
};

}  // namespace

int cmd_analyse(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help") {
    std::cout << "usage: millsim analyse liggghts DIR --out OUT\n  liggghts: the dumps and torque of a case written by millsim export liggghts, "
                 "after sh DIR/run.sh\n";
    return argc < 2 ? 2 : 0;
  }
  if (std::string(argv[1]) != "liggghts") throw InputError("millsim analyse: '" + std::string(argv[1]) + "' is not allowed; allowed: liggghts");
  cxxopts::Options opts("millsim analyse liggghts",
                        "Reads a LIGGGHTS case's dumps and torque file (millsim export liggghts, then sh DIR/run.sh) into frames and\n"
                        "runs millsim run's observers on them: summary.json (with liggghts_* run facts), timeseries.csv, flights.csv,\n"
                        "profile.csv, shell_impacts.csv as the case's scene asks. Contacts come from the overlaps in each dump.");
  opts.add_options()("case", "case directory", cxxopts::value<std::string>());
  add_out_option(opts);
  opts.add_options()("h,help", "print this help");
  opts.parse_positional({"case"});
  opts.positional_help("DIR");
  auto r = parse_or_throw(opts, argc - 1, argv + 1);
  if (handle_help(opts, r)) return 0;
  if (!r.count("case")) throw InputError("millsim analyse liggghts: no DIR given; allowed: a case directory written by millsim export liggghts");
  const std::string out_dir = out_arg(r, "millsim analyse liggghts");
  const std::string dir = r["case"].as<std::string>();
  const nlohmann::json m = read_liggghts_manifest(dir);
  // The synthetic shell sensor needs contact impulses and the collision spectrum contact onsets and forces,
  // which dumps do not hold: both are left out (docs/collision_spectrum.md).
  // The scene as exported (its name is the exported scene's; messages name the manifest it came from).
  const Scene scene = load_scene_text(m["resolved_scene_toml"].get<std::string>(), m["scene_name"].get<std::string>() + ".toml",
                                      {"outputs.shell_sensor=false", "outputs.collision_spectrum=false"});
  CaseFacts facts(m, liggghts_loop_time_s(join_path(dir, "log.liggghts")));
  RunOptions ro;
  ro.out_dir = out_dir;
  ro.command_line = "millsim analyse liggghts " + dir;
  ro.extra_observers = {&facts};
  ro.engine_factory = [&](const Scene& s, const Charge& c) { return std::make_unique<LiggghtsReplay>(s, c, dir); };
  install_interrupt_handler();
  const RunOutcome out = run_scene(scene, ro);
  const Measurements& j = out.summary;
  std::cout << "millsim analyse liggghts: " << j.count("steps") << " dumps of " << j.count("particles") << " particles; power "
            << format_significant(j.number("power_kW_full_mill")) << " kW for the full mill, torque balance error "
            << format_significant(j.number("torque_balance_rel_error")) << "; LIGGGHTS ran " << format_significant(j.number("liggghts_wall_s"))
            << " s on " << j.count("liggghts_ranks", 1) << " ranks; wrote " << ro.out_dir << "\n";
  if (out.failed) std::cerr << "millsim analyse liggghts: stopped: " << out.failure << "\n";
  if (out.interrupted) {
    std::cerr << "millsim analyse liggghts: interrupted; outputs written and marked partial" << std::endl;
    return interrupted_exit_status();
  }
  return out.failed ? kExitRun : 0;
}

}  // namespace millsim::app
