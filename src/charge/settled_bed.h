// SettledBed: a charge at rest at the end of settling, kept to start other runs from (run.bed). It is a
// particle frame file (io/frame_file.h, .msf) of the frame that reached t = 0, written by a run with
// outputs.settled_bed (observe/settled_bed_writer.h). A run from a bed takes its positions, velocities
// and spins for the charge the scene builds and starts at t = 0; the DEM contacts' tangential springs
// and Bullet's manifolds are not in a frame and start from zero at the first step.
#pragma once

#include "charge/charge.h"
#include "scene/scene.h"

namespace millsim {

/// Replaces the built charge's state by the bed's (scene.run.bed). Throws InputError naming run.bed and
/// the file when the bed cannot be read, was settled in another mill ([mill] differs), or holds other
/// particles (count, radius, mass or species of any particle differ), or a particle lies outside the slice.
void apply_settled_bed(const Scene& scene, Charge& charge);

}  // namespace millsim
