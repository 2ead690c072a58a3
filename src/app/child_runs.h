// ChildRuns: `millsim run` of many scenes in separate processes, a fixed number at a time (the study and
// the calibration sweep use it). Each run writes its directory and a log beside it (DIR.log).
// A directory left by an earlier invocation is reused (run/run_reuse.h): a run finished with the same
// scene is kept, one stopped with a checkpoint is resumed, anything else starts over.
#pragma once

#include <string>
#include <vector>

#include "run/run_reuse.h"
#include "scene/scene.h"

namespace millsim::app {

struct ChildRun {
  std::string name;               ///< label in the progress lines
  std::string scene_path;         ///< scene file
  std::vector<std::string> sets;  ///< --set overrides, section.key=value
  std::string out_dir;            ///< the run's output directory; its log is out_dir + ".log"
  std::string scene_toml;         ///< the resolved scene it runs (Scene::resolved_toml), to recognise an earlier run of it
  double cost = 0;                ///< expected work, any unit shared by the list (e.g. particles x simulated s); sets the launch order
  int status = -1;                ///< exit status of the run (-1: not run or killed)
  double wall_s = 0;              ///< wall time of this invocation's part of the run (0 when kept). s
  RunReuse reuse = RunReuse::Start;  ///< what was done with an earlier run in out_dir
};

/// Runs every entry with this executable's `run` command, `jobs` at a time, costliest first (ties in list
/// order: the last run to start is a short one, so the others' cores idle less at the end), reusing what out_dir holds
/// unless `restart`; fills status, wall_s and reuse and, unless `quiet`, prints a line on stderr when each
/// run starts and ends. Returns false when a run was interrupted (Ctrl-C, SIGTERM: exit 130 or 143; it
/// left a checkpoint): the runs not yet started are then not started, and the caller should stop.
bool run_children(std::vector<ChildRun>& runs, int jobs, bool quiet = false, bool restart = false);

/// A run's expected work for ChildRun::cost: the particles the scene implies x its simulated time.
double child_run_cost(const Scene& s);

/// `s` quoted for a POSIX shell.
std::string shell_quote(const std::string& s);

}  // namespace millsim::app
