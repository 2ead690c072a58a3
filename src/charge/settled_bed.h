// SettledBed: a charge kept to start other runs from (run.bed), as a particle frame file (io/frame_file.h,
// .msf). Which of the two a frame is, its own header says (its time against its step dt_s): either the
// frame that reached t = 0 within half a step, written by a run with outputs.settled_bed
// (observe/settled_bed_writer.h): the run starts from the charge at rest at t = 0; or any frame a run of
// this mill and charge wrote while the drum turned (frames/frame_N.msf, t > dt/2): the run continues that
// turning charge from the frame's time and drum angle, skipping the start-up transient another run has
// already paid for. A run from a bed takes its positions, velocities and spins for the charge the scene
// builds; the DEM contacts' tangential springs and Bullet's manifolds are not in a frame and start from
// zero at the first step.
#pragma once

#include "charge/charge.h"
#include "scene/scene.h"

namespace millsim {

/// Replaces the built charge's state by the bed's (scene.run.bed). Throws InputError naming run.bed and
/// the file when the bed cannot be read, was settled in another mill ([mill] differs), or holds other
/// particles (count, radius, mass or species of any particle differ), or a particle lies outside the slice;
/// and a frame without a step (dt_s), one of settling (t < -dt/2), one at or after this run's end (run.duration_s), or one whose drum
/// turns at another speed than this scene's at its time (another run.spinup_s). Sets the charge's start
/// time and drum angle to the frame's.
void apply_settled_bed(const Scene& scene, Charge& charge);

}  // namespace millsim
