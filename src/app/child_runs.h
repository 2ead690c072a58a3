// ChildRuns: `millsim run` of many scenes in separate processes, a fixed number at a time (the study and
// the calibration sweep use it). Each run writes its directory and a log beside it (DIR.log).
#pragma once

#include <string>
#include <vector>

namespace millsim::app {

struct ChildRun {
  std::string name;               ///< label in the progress lines
  std::string scene_path;         ///< scene file
  std::vector<std::string> sets;  ///< --set overrides, section.key=value
  std::string out_dir;            ///< the run's output directory; its log is out_dir + ".log"
  int status = -1;                ///< exit status of the run (-1: not run or killed)
  double wall_s = 0;              ///< wall time of the run. s
};

/// Runs every entry with this executable's `run` command, `jobs` at a time; fills status and wall_s and,
/// unless `quiet`, prints a line on stderr when each run starts and ends.
void run_children(std::vector<ChildRun>& runs, int jobs, bool quiet = false);

/// `s` quoted for a POSIX shell.
std::string shell_quote(const std::string& s);

}  // namespace millsim::app
