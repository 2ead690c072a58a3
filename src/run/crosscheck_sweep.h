// CrosscheckSweep: the crosscheck (run/crosscheck.h) as a sweep of two runs: the same scene and seed
// through Bullet and the spring-dashpot engine, one after the other in this process (so each wall time is
// measured on a quiet machine), into DIR/bullet and DIR/dem, then DIR/crosscheck.csv and a table on stdout.
// `millsim crosscheck` is its command line.
#pragma once

#include <string>
#include <vector>

#include "run/crosscheck.h"
#include "run/sweep.h"

namespace millsim {

/// What a crosscheck is run with.
struct CrosscheckRequest {
  std::string scene_path;         ///< the scene
  std::string dir;                ///< output directory
  std::vector<std::string> sets;  ///< --set overrides for both engines
  SweepOptions sweep;             ///< quiet, shared beds (one run at a time, each started afresh)
  bool progress = false;          ///< draw each run's progress line
  std::string command_line;       ///< recorded in each run's manifest.json
};

/// The two runs, Bullet first (their scenes loaded and checked against the engines, the DEM's time-step
/// limit included).
std::vector<SweepRun> plan_crosscheck(const CrosscheckRequest& q);

/// Runs both engines, writes crosscheck.csv and prints the table. Returns 0 when every judged metric is
/// within its tolerance, kExitRun otherwise; a run stopped by a health check or interrupted is a RunError.
int run_crosscheck(const CrosscheckRequest& q, const RunLauncher& launch);

/// run_crosscheck with the runner in this process.
int run_crosscheck(const CrosscheckRequest& q);

}  // namespace millsim
