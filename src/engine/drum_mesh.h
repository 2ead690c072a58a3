// DrumMesh: the drum of a scene as triangle meshes (for codes that take STL walls, such as LIGGGHTS, and for
// the drum files of the VTK output, io/vtk_writer.h):
// the inner faces of the shell staves, the three exposed faces of every lifter bar (both sides and the
// top) — or, for a mesh liner (wave or STL), its triangles as the shell — and the two end walls as polygons of the shell's outer corner radius. Triangles are wound so
// that their normals point into the drum, at drum angle 0, in the mill frame of scene.h (m).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/drum_geometry.h"

namespace millsim {

struct Triangle {
  Eigen::Vector3d a, b, c;  ///< vertices. m
  Eigen::Vector3d normal() const { return (b - a).cross(c - a).normalized(); }
};

struct DrumMesh {
  std::vector<Triangle> shell;      ///< stave inner faces, or a mesh liner's triangles
  std::vector<Triangle> lifters;    ///< lifter side and top faces
  std::vector<Triangle> end_walls;  ///< the walls x = -l/2 and x = +l/2
};

/// The meshes of a drum geometry; each end wall is a fan of `end_wall_segments` triangles.
DrumMesh make_drum_mesh(const DrumGeometry& g, int end_wall_segments = 72);

/// The mesh at drum angle `drum_angle_rad` (rad, from t = 0 in the direction of rotation): every vertex of
/// `at_zero` (the mesh at drum angle 0) turned by drum_rotation(drum_angle_rad) about the mill axis.
DrumMesh posed(const DrumMesh& at_zero, double drum_angle_rad);

/// Writes an ASCII STL file (solid `name`); throws RunError on an I/O failure.
void write_stl(const std::string& path, const std::string& name, const std::vector<Triangle>& triangles);

}  // namespace millsim
