// LinerSweep: the liner study (run/liner_study.h) as a sweep: the 0 % scene with every liner of the table,
// each run read back, judged and written up (liners.csv, liners.md, liners.png). `millsim liners` is its
// command line.
#pragma once

#include <string>
#include <vector>

#include "run/liner_study.h"
#include "run/sweep.h"

namespace millsim {

/// What a liner study is run with.
struct LinerSweepRequest {
  std::string scene_path;         ///< the 0 % scene (a scene with coal is refused)
  std::string dir;                ///< the study directory; runs in DIR/runs/<liner>
  std::string engine = "dem";     ///< engine name
  double duration_s = 4;          ///< rotation time of every run (> 0). s
  std::vector<std::string> sets;  ///< --set overrides for every run
  SweepOptions sweep;             ///< jobs, quiet, restart, shared beds
  bool report_only = false;       ///< run nothing: rewrite the outputs from DIR/runs
};

/// Every liner's run (its scene loaded and validated), in the table's order.
std::vector<SweepRun> plan_liner_sweep(const LinerSweepRequest& q);

/// Runs the liners (or reads the stored runs), judges them, writes the report and prints the liners that
/// meet all four statements. Returns 0, kExitRun when a run failed, 128 + the signal when interrupted.
int run_liner_sweep(const LinerSweepRequest& q, const RunLauncher& launch = child_process_launcher());

}  // namespace millsim
