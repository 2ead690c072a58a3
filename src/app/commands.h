// The millsim program's commands. Each takes the arguments after its name (argv[0] = "millsim <cmd>")
// and returns the exit status; InputError and RunError propagate to main(), which prints them.
#pragma once

#include <string>
#include <vector>

namespace millsim::app {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(int argc, char** argv);
};

/// All commands, in the order `millsim --help` lists them.
const std::vector<Command>& commands();

int cmd_theory(int argc, char** argv);
int cmd_charge(int argc, char** argv);
int cmd_check(int argc, char** argv);
int cmd_keys(int argc, char** argv);
int cmd_run(int argc, char** argv);
int cmd_bench(int argc, char** argv);
int cmd_render(int argc, char** argv);
int cmd_study(int argc, char** argv);
int cmd_liners(int argc, char** argv);
int cmd_stability(int argc, char** argv);
int cmd_crosscheck(int argc, char** argv);
int cmd_convergence(int argc, char** argv);
int cmd_calibrate(int argc, char** argv);
int cmd_estimate(int argc, char** argv);
int cmd_export(int argc, char** argv);
int cmd_analyse(int argc, char** argv);

}  // namespace millsim::app
