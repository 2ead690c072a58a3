// LiggghtsAnalysis: `millsim analyse liggghts`, a finished LIGGGHTS case (millsim export liggghts, then
// sh DIR/run.sh) read back into frames (liggghts/liggghts_replay.h) and run through the observers of a
// millsim run of its scene, writing the same summary.json and CSV files with the LIGGGHTS run's own facts
// (liggghts_* entries) added.
#pragma once

#include <string>

#include "run/runner.h"

namespace millsim {

/// Runs the case in `case_dir` into `out_dir`. The synthetic shell sensor and the collision spectrum are
/// left out: they need contact impulses, onsets and forces, which dumps do not hold
/// (docs/collision_spectrum.md). Throws InputError naming the file when the case is missing or bad.
RunOutcome analyse_liggghts_case(const std::string& case_dir, const std::string& out_dir);

}  // namespace millsim
