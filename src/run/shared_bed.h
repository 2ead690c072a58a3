// SharedBed: one settled bed for every run of the same mill, charge, contact laws and settling, so that a
// command running one scene many times (convergence: every knob; crosscheck: both engines; calibrate:
// repeated fills; study: each fill) settles it once instead of once per run.
//
// The bed is settled by the DEM engine with its default settings (it is deterministic and bit-identical
// for any thread count) from the scene with its [engine] and [outputs] sections removed, and run times
// set to end at t = 0; that scene's resolved text is the bed's key (its FNV-1a hash names the folder
// BEDS/<hash>/, which holds settled_bed.msf and the settling run's summary.json and manifest.json). The
// runs then start from it (run.bed) at t = 0, whichever engine they use: the packing at rest is the same
// physics in both, and the statistics start at run.startup_s after the drum has turned.
#pragma once

#include <string>

#include "scene/scene.h"

namespace millsim {

/// The scene that settles `scene`'s bed (see above).
Scene bed_scene(const Scene& scene);

/// The key of `scene`'s bed: the FNV-1a hash of bed_scene's resolved text, which names its folder BEDS/<key>/.
std::string shared_bed_key(const Scene& scene);

struct SharedBed {
  std::string path;   ///< the settled_bed.msf to pass as run.bed
  bool made = false;  ///< false: it was there already (this or an earlier invocation)
  double wall_s = 0;  ///< wall time of the settling when made. s
  std::string why;    ///< when made over a bed that was there: why ("--restart", or what was wrong with it)
};

/// What is wrong with the bed file `path` as the bed of `scene` ("" when nothing): it must be a regular
/// file, a frame the settling of bed_scene(scene) wrote (the same resolved scene), at the end of settling,
/// every position, velocity and spin finite. Never throws.
std::string shared_bed_damage(const std::string& path, const Scene& scene);

/// The bed of `scene` under beds_dir, settled now if it is not there yet, or is damaged (shared_bed_damage:
/// its folder is cleared and the bed settled again), or when `fresh` (--restart). Throws RunError when the
/// settling fails its health checks, and InputError for a scene the DEM engine refuses.
SharedBed shared_bed(const Scene& scene, const std::string& beds_dir, bool fresh = false);

}  // namespace millsim
