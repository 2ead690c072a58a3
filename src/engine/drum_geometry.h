// DrumGeometry: the walls of the drum, shared by both engines and the renderer. Shell staves and lifter
// bars are boxes fixed in the drum; end walls are the planes x = -l/2 and x = +l/2 of the slice.
// Boxes are given in the drum's own frame (drum angle 0); at drum angle phi a box whose centre direction
// is at shell angle a lies at shell angle a + phi (the drum rotates about -x).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "scene/scene.h"

namespace millsim {

/// A wall box of the drum.
struct DrumBox {
  enum Kind : std::uint8_t { Stave = 0, Lifter = 1 };
  Kind kind = Stave;
  double angle_rad = 0;          ///< shell angle (from C, rotation direction) of the box centre at drum angle 0. rad
  double center_radius_m = 0;    ///< distance of the box centre from the axis. m
  double half_radial_m = 0;      ///< half extent along the radial direction. m
  double half_tangential_m = 0;  ///< half extent along the shell's direction of motion. m
  double half_axial_m = 0;       ///< half extent along the mill axis. m
  double inner_radius_m() const { return center_radius_m - half_radial_m; }
};

/// Unit radial direction (y, z) at shell angle a: (-sin a, -cos a).
inline Eigen::Vector3d radial_dir(double a) { return {0.0, -std::sin(a), -std::cos(a)}; }
/// Unit tangential direction (y, z) at shell angle a, along increasing a: (-cos a, sin a).
inline Eigen::Vector3d tangential_dir(double a) { return {0.0, -std::cos(a), std::sin(a)}; }
/// Rotation of the drum by angle phi (rad) in its direction of rotation: a rotation about x by -phi.
inline Eigen::Matrix3d drum_rotation(double phi) { return Eigen::AngleAxisd(-phi, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

struct LinerMesh;

struct DrumGeometry {
  double radius_m = 0;           ///< inner shell radius R (stave inner faces). m
  double half_length_m = 0;      ///< half the slice length: end walls at x = +-half_length_m. m
  double stave_thickness_m = 0;  ///< m
  std::vector<DrumBox> staves;   ///< shell staves (inner faces tangent to the circle of radius R); none with a mesh liner
  std::vector<DrumBox> lifters;  ///< lifter bars on the shell; none with a mesh liner
  /// A mesh liner (mill.liner.kind wave or stl): the drum's whole inner surface, in place of staves and bars.
  std::shared_ptr<const LinerMesh> mesh;

  /// Largest distance from the axis of a point on the shell's inner surface: R / cos(pi / N) for N staves, the
  /// farthest vertex of a mesh liner. m
  double shell_corner_radius_m() const;
  /// The liner's section at x = 0 as segments (y0, z0, y1, z1) in the drum frame at angle 0 (for pictures): the
  /// mesh's triangles cut by the plane x = 0; empty without a mesh. m
  std::vector<Eigen::Vector4d> mesh_section() const;

  /// Orientation of a box at drum angle phi: columns are its axial, tangential and radial axes.
  static Eigen::Matrix3d box_rotation(const DrumBox& b, double phi);
  /// Centre of a box at drum angle phi (mill frame). m
  static Eigen::Vector3d box_center(const DrumBox& b, double phi);
};

/// The drum of a scene: N staves of the scene's thickness and lifter bars (mill.liner.kind bars), or the mesh of a
/// wave or STL liner; end walls at +-slice/2.
DrumGeometry make_drum_geometry(const Scene& scene);

}  // namespace millsim
