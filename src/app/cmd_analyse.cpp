// millsim analyse liggghts DIR --out OUT: a finished LIGGGHTS case (millsim export liggghts) read back
// into frames and run through the observers of millsim run (run/liggghts_analysis.h), writing the same
// summary.json and CSV files.
#include <iostream>

#include "app/cli_util.h"
#include "app/commands.h"
#include "run/liggghts_analysis.h"
#include "util/error.h"
#include "util/format.h"

namespace millsim::app {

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
  opts.parse_positional({"case"});
  opts.positional_help("DIR");
  cxxopts::ParseResult r;
  if (!parse_command(opts, argc - 1, argv + 1, r)) return 0;
  if (!r.count("case")) throw InputError("millsim analyse liggghts: no DIR given; allowed: a case directory written by millsim export liggghts");
  const std::string out_dir = out_arg(r, "millsim analyse liggghts");
  install_interrupt_handler();
  const RunOutcome out = analyse_liggghts_case(r["case"].as<std::string>(), out_dir);
  const Measurements& j = out.summary;
  std::cout << "millsim analyse liggghts: " << j.count("steps") << " dumps of " << j.count("particles") << " particles; power "
            << format_significant(j.number("power_kW_full_mill")) << " kW for the full mill, torque balance error "
            << format_significant(j.number("torque_balance_rel_error")) << "; LIGGGHTS ran " << format_significant(j.number("liggghts_wall_s"))
            << " s on " << j.count("liggghts_ranks", 1) << " ranks"
            << (j.text("liggghts_ranks_from") == "log.liggghts" ? std::string() : " (the export's --np: its log has no loop line)") << "; wrote " << out_dir
            << "\n";
  if (out.failed) std::cerr << "millsim analyse liggghts: stopped: " << out.failure << "\n";
  if (out.interrupted) {
    std::cerr << "millsim analyse liggghts: interrupted; outputs written and marked partial" << std::endl;
    return interrupted_exit_status();
  }
  return out.failed ? kExitRun : 0;
}

}  // namespace millsim::app
