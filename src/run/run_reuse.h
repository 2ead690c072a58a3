// RunReuse: what a command that runs many scenes into one folder (study, calibrate, convergence,
// crosscheck) may keep of a run directory left by an earlier invocation. A run that finished with the same
// resolved scene is kept as it is, once its folder passed the one check of a kept run (run/kept_run.h);
// one that stopped with a checkpoint for the same scene is resumed; any other (another scene, no
// checkpoint, damaged files) is started over. The decision never throws: damage is a reason to start over.
// The scene is compared wherever the sweep folder now lies (a moved folder keeps its runs).
#pragma once

#include <optional>
#include <string>

#include "observe/measurements.h"
#include "run/kept_run.h"
#include "scene/scene.h"

namespace millsim {

enum class RunReuse {
  Start,   ///< nothing usable: run from the start (the directory is cleared first)
  Resume,  ///< DIR/checkpoint.msc was written for this scene: millsim run --resume DIR
  Keep,    ///< DIR holds a finished run of this scene, every file checked (check_kept_run)
};

/// The decision on one run directory.
struct ReuseDecision {
  RunReuse reuse = RunReuse::Start;
  std::string why;                      ///< a few words on the decision for the progress lines
  std::optional<Measurements> summary;  ///< the kept run's summary (Keep only)
};

/// Looks at `dir` for a run of `scene`; `files` (optional) checks the files the command's report reads.
ReuseDecision decide_run_reuse(const std::string& dir, const Scene& scene, const KeptFilesCheck& files = {});

/// Before a Resume: a checkpoint written where the sweep folder lay before it was moved names its shared
/// bed there; its scene is given the bed where it now is (the same bed: same_sweep_scene), so that the
/// resumed run finds it. Nothing changes for a checkpoint of exactly `scene`. Throws InputError when the
/// checkpoint cannot be read or rewritten.
void relocate_checkpoint(const std::string& dir, const Scene& scene);

/// The word for a decision: "start", "resume", "keep".
const char* run_reuse_name(RunReuse r);

}  // namespace millsim
