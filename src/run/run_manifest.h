// RunManifest: what manifest.json holds of one run: how it was made (version, commit, compiler, Bullet, host,
// build type, command line), when it started and was resumed, the engine's settings, the charge and the
// resolved scene — everything needed to run it again.
#pragma once

#include <nlohmann/json.hpp>

#include "run/live_run.h"
#include "run/run_plan.h"

namespace millsim {

/// The manifest of a run.
nlohmann::json run_manifest(const RunPlan& plan, const LiveRun& run);

}  // namespace millsim
