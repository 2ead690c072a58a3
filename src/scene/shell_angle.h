// Shell angle theta: where on the shell a point of the mill's cross-section lies, in the frame of
// scene/scene.h (x the mill axis, O the mill centre, z up; the drum turns so that the shell at its lowest
// point moves towards -y, angular velocity (-omega, 0, 0)).
//
// Zero and direction: theta = 0 at the bottom point C = (y, z) = (0, -R), increasing in the direction of
// the shell's rotation (about -x): 90 deg is the mid-height of the lifting (-y) side, 180 deg the top,
// 270 deg the mid-height of the falling (+y) side. theta = atan2(-y, -z) mapped to [0, 360); it depends
// only on the direction from the axis, not on the distance. The paper's B = (0.83, -1.54) m is at 331.7 deg.
#pragma once

#include <cmath>

namespace millsim {

/// Shell angle theta of the point (y, z) (m, mill frame): from C, in the rotation direction, in [0, 360). deg
double shell_theta_deg(double y, double z);

/// shell_theta_deg(y, z) < 180, the lifting half of the shell, exactly (same result for every input: zeros of
/// either sign, values near the boundary, non-finite ones), without the arctangent away from the boundary
/// (the tracker asks it of every ball near the shell at every step).
bool shell_lifting_half(double y, double z);

/// A shell angle on the branch [90, 450) that the tracker's statistics use (impacts lie on the falling side
/// and just past C, so a spread of landings across C stays in one piece: 367 is 7 deg past C). Analyses
/// that compare or fit angles (the study's fill fits, calibration lines) take them on this branch. NaN stays
/// NaN. deg
double shell_theta_unwrapped_deg(double deg);

/// A shell angle of any branch at or above -360 deg (the tracker's [90, 450), detachment's [-90, 270)) taken
/// back to [0, 360), as summaries store angles. NaN stays NaN. deg
inline double shell_theta_wrapped_deg(double deg) { return std::fmod(deg + 360.0, 360.0); }

/// The smaller angle between two shell angles, in [0, 180] (a toe at 2 deg and one at 354 deg are 8 deg
/// apart, not 352). deg
double shell_angle_gap_deg(double a_deg, double b_deg);

}  // namespace millsim
