// RunReuse: what a command that runs many scenes into one folder (study, calibrate, convergence,
// crosscheck) may keep of a run directory left by an earlier invocation. A run that finished with the same
// resolved scene is kept as it is; one that stopped with a checkpoint for the same scene is resumed; any
// other (another scene, no checkpoint, damaged files) is started over.
#pragma once

#include <string>

#include "scene/scene.h"

namespace millsim {

enum class RunReuse {
  Start,   ///< nothing usable: run from the start (the directory is cleared first)
  Resume,  ///< DIR/checkpoint.msc was written for this scene: millsim run --resume DIR
  Keep,    ///< DIR/summary.json is complete (not partial) and DIR/manifest.json holds this scene
};

/// Looks at `dir` for a run of `resolved_toml` (Scene::resolved_toml); `why` (optional) gets a few words
/// on the decision for the progress lines.
RunReuse run_reuse(const std::string& dir, const std::string& resolved_toml, std::string* why = nullptr);

/// The word for a decision: "start", "resume", "keep".
const char* run_reuse_name(RunReuse r);

}  // namespace millsim
