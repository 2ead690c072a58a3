// CrosscheckSweep: the crosscheck (run/crosscheck.h) as a sweep of two runs: the same scene and seed
// through Bullet and the spring-dashpot engine, one after the other in this process (so each wall time is
// measured on a quiet machine), into DIR/bullet and DIR/dem, then DIR/crosscheck.csv and a table on stdout.
// With `extend`, while a metric is not resolved both runs are run again, longer (a finished run cannot be
// continued: its checkpoint is removed at its end and refused for a longer run.duration_s), from the same
// settled bed and seed, up to max_duration_s. `millsim crosscheck` is its command line.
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
  bool extend = false;            ///< run both again, longer, while a metric is not resolved (--extend-until-resolved)
  double max_duration_s = 0;      ///< the longest run.duration_s `extend` goes to (0: 4 x the scene's). s
};

/// The two runs, Bullet first (their scenes loaded and checked against the engines, the DEM's time-step
/// limit included), rotating for duration_s (0: the scene's run.duration_s). s
std::vector<SweepRun> plan_crosscheck(const CrosscheckRequest& q, double duration_s = 0);

/// The longest run.duration_s of an extended crosscheck of `scene` (the scene with q's overrides): q's
/// max_duration_s, or 4 x the scene's run.duration_s. InputError when it is given without extend, or is
/// shorter than the scene's run.duration_s. s
double crosscheck_max_duration_s(const CrosscheckRequest& q, const Scene& scene);

/// Runs both engines (again and longer while a metric is not resolved, with q.extend), writes
/// crosscheck.csv and prints the table. Returns 0 when every judged metric passes, kExitRun when one fails
/// (or is missing), kExitNotResolved when none fails but one is not resolved; a run stopped by a health
/// check or interrupted is a RunError.
int run_crosscheck(const CrosscheckRequest& q, const RunLauncher& launch);

/// run_crosscheck with the runner in this process.
int run_crosscheck(const CrosscheckRequest& q);

}  // namespace millsim
