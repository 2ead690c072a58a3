// Runner: one simulation from a scene to its outputs, in stages: the plan (run/run_plan.h: the charge, the
// engine, the observers the scene asks for, every check, before any file exists), the live run
// (run/live_run.h: begin or resume, step, checkpoint), then the summary (run/run_summary.h) and the manifest
// (run/run_manifest.h). Ctrl-C (SIGINT) or SIGTERM ends the run cleanly with what was measured marked as
// partial (run/interrupt.h).
//
// Checkpoints: a run with an output directory writes DIR/checkpoint.msc (io/checkpoint_file.h: the
// engine's state and every observer's) when it is interrupted or stopped (RunOptions::stop_at_s), and with
// outputs.checkpoint_every_s > 0 also at that interval and at the end of settling. A run resumed from it
// (RunOptions::resume) ends with the outputs of one uninterrupted run; with the DEM engine bit for bit.
// A run that reaches its end removes its checkpoint.
#pragma once

#include "run/interrupt.h"
#include "run/run_checkpoint.h"
#include "run/run_options.h"
#include "run/run_plan.h"
#include "run/run_summary.h"

namespace millsim {

/// Runs a scene. Health failures (with run.on_health = "stop") end the run with outcome.failed set and
/// the files written as partial; input errors throw InputError before anything is written.
RunOutcome run_scene(const Scene& scene, const RunOptions& options);

}  // namespace millsim
