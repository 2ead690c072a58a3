// KeptRun: the one check that a run folder an earlier invocation of a sweep left is what it claims, before
// the sweep keeps it (run/run_reuse.h): its manifest.json holds this scene, its summary.json is a finished
// run's with every entry of the right type, and the files the command's report reads are readable. Every
// file is checked by the readers' one rule (io/input_file.h: a regular file of a bounded size, not a
// writer's temporary; a directory or a FIFO in its place is damage, never read).
// The check never throws: anything wrong is a reason to start the run over, in a few words that name the file.
//
// The scene is compared where the sweep folder is left out: a run.bed that is the sweep's shared bed of
// the scene (BEDS/<shared_bed_key>/settled_bed.msf, run/shared_bed.h) is the same bed wherever the folder
// now lies, so a moved sweep folder keeps its runs.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "observe/measurements.h"
#include "scene/scene.h"

namespace millsim {

/// A command's check of the files its report reads from a kept run folder (beyond summary.json and
/// manifest.json): throws InputError naming the file when one is missing or damaged.
using KeptFilesCheck = std::function<void(const std::string& dir, const Scene& scene, const Measurements& summary)>;

/// What check_kept_run found.
struct KeptRun {
  std::optional<Measurements> summary;  ///< the run's summary when the folder holds a finished run of the scene
  std::string why;                      ///< otherwise why not ("its summary.json is partial", ...)
};

/// Checks `dir` as a finished run of `scene` (see above); `files` (optional) checks the report's files.
KeptRun check_kept_run(const std::string& dir, const Scene& scene, const KeptFilesCheck& files = {});

/// Whether `stored_toml` (a manifest's or checkpoint's resolved scene) is `scene`'s resolved text, its
/// run.bed compared as the shared bed of the scene wherever its sweep folder lies.
bool same_sweep_scene(const std::string& stored_toml, const Scene& scene);

}  // namespace millsim
