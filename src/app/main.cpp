// millsim: a DEM simulator of the charge of a tumbling ball mill. See README.md.
#include <cstring>
#include <vector>
#include <iostream>

#include "app/commands.h"
#include "run/interrupt.h"
#include "util/error.h"
#include "util/exit_guard.h"
#include "util/suggest.h"

namespace millsim::app {

const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      {"theory", "the paper's theory: detachment, collision point D, max-vibration point B, theta (Table 1, Fig. 3)", cmd_theory},
      {"charge", "build a scene's charge and report counts, masses, bulk volumes and the static bed", cmd_charge},
      {"check", "parse and validate a scene, print every key it uses resolved", cmd_check},
      {"keys",
       "the reference of every scene key: type, default, unit, allowed values (--markdown: the table of docs/scenes.md; --summary: the entries of summary.json)",
       cmd_keys},
      {"run", "run one scene (settle, rotate, measure power, track, record)", cmd_run},
      {"bench", "benchmark table: wall time per simulated second, particle-steps/s, memory", cmd_bench},
      {"render", "render stored particle frames (.msf) to PNG, as the snapshots of a run", cmd_render},
      {"study", "the paper study: four fill levels, Tables 1-4, Figs. 3 and 5-11, report.md", cmd_study},
      {"liners", "the 0 % mill over a table of liners, judged against what the paper says about its charge", cmd_liners},
      {"stability", "stiff and extreme cases for each engine: sensible result or clear refusal", cmd_stability},
      {"crosscheck", "one scene through both engines, metric by metric against stated tolerances", cmd_crosscheck},
      {"convergence", "error against run time: each engine's accuracy knobs swept against a converged reference", cmd_convergence},
      {"calibrate", "the fill-level meter: a fill sweep, calibration curves of the vibration angles and power, robustness", cmd_calibrate},
      {"export", "export liggghts SCENE: the scene as an MPI-ready LIGGGHTS case (script, STL meshes, particles, run.sh)", cmd_export},
      {"analyse", "analyse liggghts DIR: a LIGGGHTS case's dumps through millsim's observers (summary.json as millsim run)", cmd_analyse},
      {"estimate", "the fill level from a measured angle (or a run), through a calibration", cmd_estimate},
  };
  return list;
}

}  // namespace millsim::app

namespace {

/// The commands that stop cleanly when told to (SIGINT, SIGTERM, SIGHUP at any stage: their children
/// stopped and waited for, exit 128 + the signal, how to continue); `run` and `analyse` install the handler
/// themselves. Every other command dies of the signal, once its children have (util/process_launcher.h).
bool stops_cleanly(const char* name) {
  for (const char* c : {"study", "calibrate", "liners", "convergence", "crosscheck", "stability"})
    if (!std::strcmp(name, c)) return true;
  return false;
}

void print_usage() {
  std::cout << "millsim " MILLSIM_VERSION
               " - DEM simulator of the charge in a tumbling ball mill\n\n"
               "usage: millsim <command> [options]     (millsim <command> --help for its options)\n\ncommands:\n";
  for (const auto& c : millsim::app::commands()) std::cout << "  " << c.name << std::string(12 - std::strlen(c.name), ' ') << c.summary << "\n";
  std::cout << "\nUnits are SI; angles are in degrees, theta measured on the shell from the bottom point C\n"
               "in the direction of the shell's rotation (docs/frame.md).\n"
               "Exit status: 0 ok, 2 bad input, 3 numerical trouble in a run, 70 internal error (a bug: please report it),\n"
               "130 interrupted (Ctrl-C, SIGINT), 143 terminated (SIGTERM), 129 hung up (SIGHUP); a signal reaches every\n"
               "process millsim started.\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    print_usage();
    return argc < 2 ? millsim::kExitInput : millsim::kExitOk;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::cout << "millsim " MILLSIM_VERSION " (" MILLSIM_BUILD_TYPE "; Bullet: " MILLSIM_BULLET_BUILD ")\n";
    return 0;
  }
  for (const auto& c : millsim::app::commands()) {
    if (std::strcmp(argv[1], c.name) != 0) continue;
    std::string prog = std::string("millsim ") + c.name;
    argv[1] = prog.data();
    if (stops_cleanly(c.name)) millsim::install_interrupt_handler();
    return millsim::run_guarded([&] { return c.run(argc - 1, argv + 1); }, std::cerr, prog);
  }
  std::vector<std::string> names;
  for (const auto& c : millsim::app::commands()) names.push_back(c.name);
  std::cerr << "millsim: error: unknown command '" << argv[1] << "'" << millsim::did_you_mean(argv[1], names) << "; allowed:";
  for (const auto& c : millsim::app::commands()) std::cerr << " " << c.name;
  std::cerr << " (see millsim --help)" << std::endl;
  return millsim::kExitInput;
}
