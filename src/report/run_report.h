// RunReport: what `millsim run` says about a run it has run: the summary lines on stdout (three significant
// digits, what the measurements resolve; summary.json keeps every digit), then on stderr the overlap
// warning and why the run ended early (a health check, an interrupt), and the exit status that follows.
#pragma once

#include <ostream>
#include <string>

#include "run/runner.h"

namespace millsim {

/// Prints the report of `outcome`, a run of the scene `scene_name` that wrote `out_dir`, on `out` (summary,
/// "stopped at" with how to continue) and `err` (warnings, failure, interruption with how to continue).
/// Returns the exit status: kExitRun when a health check stopped the run, interrupted_exit_status() when it
/// was interrupted, else 0.
int report_run(const std::string& scene_name, const RunOutcome& outcome, const std::string& out_dir, std::ostream& out, std::ostream& err);

}  // namespace millsim
