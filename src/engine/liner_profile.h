// LinerProfile: liners that are the same all along the mill axis (bars on staves, waves), given by their
// cross-section: a closed polygon in the drum's (y, z) plane at drum angle 0, in the order of increasing shell
// angle, and its extrusion along x into the triangles of a mesh liner (engine/liner_mesh.h). The wave liner is
// built this way; so is the STL of a bars liner (millsim export liner), which proves the mesh contacts against
// the boxes the engines use for bars.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/drum_geometry.h"
#include "engine/drum_mesh.h"

namespace millsim {

using LinerProfile = std::vector<Eigen::Vector2d>;  ///< corners (y, z) in the drum frame. m

/// The inner boundary of the staves and lifter bars of `g` (a bars drum): the regular polygon of the stave faces
/// with each bar's side faces and top cut into it, as the engines' boxes present it to a particle.
LinerProfile bars_profile(const DrumGeometry& g);

/// A wave liner: radius R - A (1 - cos(n a)) / 2 at shell angle a (troughs on the shell radius R, crests A higher),
/// sampled at `segments` points per wave (one flat facet each). R, A in m.
LinerProfile wave_profile(double radius_m, int waves, double amplitude_m, int segments);

/// The liner's triangles: a mesh liner's own, or a bars drum's profile extruded as far along x as its staves reach.
std::vector<Triangle> liner_triangles(const DrumGeometry& g);

/// The profile extruded from x = -half_length_m to +half_length_m: two triangles per side, wound into the drum.
std::vector<Triangle> extrude_profile(const LinerProfile& p, double half_length_m);

}  // namespace millsim
