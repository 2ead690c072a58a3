// RunSummary: what summary.json holds of one run: the run's own facts (scene, engine, charge, steps, wall
// time, how it ended) in the names of observe/measurement_catalogue.h, then each observer's measurements and
// the hash of the final state.
#pragma once

#include "run/live_run.h"
#include "run/run_options.h"
#include "run/run_plan.h"

namespace millsim {

/// Fills out.summary and out.state_hash; the observers finish here (they write their files).
void summarise_run(const RunPlan& plan, const LiveRun& run, RunOutcome& out);

/// The run's header line: "millsim run: NAME (ENGINE, N balls, M coal, dt = X s)", printed on stderr before
/// the progress bar and first on stdout in the report (report/run_report.h). dt in s.
std::string run_header_line(const std::string& scene_name, const std::string& engine, long long balls, long long coal, double dt_s);

/// Hash of the particle state of a frame (positions and velocities, bit for bit).
std::string state_hash(const Frame& f);

}  // namespace millsim
