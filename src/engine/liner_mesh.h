// LinerMesh: a liner given as a triangle mesh (mill.liner.kind = "stl" or "wave"), checked once and kept with
// its topology for the engines' contacts. The mesh is the drum's inner surface with its lifters, in the drum's
// own frame (drum angle 0, the mill frame of scene/scene.h: x the axis, m), wound so that every triangle's
// normal (right-hand rule, a -> b -> c) points into the drum. It turns with the drum; the end walls stay planes.
//
// What the checks ask of a mesh (make_liner_mesh refuses anything else, naming the source and triangle number,
// 1-based as in the file):
//   - no degenerate triangle (an edge shorter than 1e-6 of the mesh's size, or an area below 1e-12 of its size
//     squared);
//   - closed where it must be: every edge is shared by exactly two triangles, except the edges of the mesh's two
//     open ends, which lie in the planes x = x_min and x = x_max (the end walls close the slice there); the ends
//     must reach the end walls (x_min <= -half_length, x_max >= +half_length);
//   - consistently wound: the two triangles of an edge traverse it in opposite directions (an inverted triangle
//     breaks this), and wound into the drum: the mesh's area-weighted normals point towards the axis;
//   - inside the shell: no vertex farther from the axis than max_radius_m;
//   - not too large: at most max_triangles triangles.
// Facets: edge-connected triangles whose normals agree within 1e-4 rad form one facet (float STL noise is ~1e-6 rad) (a planar patch, such as a
// stave face cut into two triangles); the engines treat a facet as one wall (one contact, one history).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/drum_mesh.h"

namespace millsim {

/// What make_liner_mesh accepts.
struct LinerMeshLimits {
  double half_length_m = 0;            ///< the slice's end walls at x = +-half_length_m; the mesh must reach both. m
  double max_radius_m = 0;             ///< largest distance of a vertex from the axis. m
  std::size_t max_triangles = 2000000; ///< more is refused (memory and time)
};

struct LinerMesh {
  std::vector<Eigen::Vector3d> vertices;          ///< welded vertices, drum frame at angle 0. m
  std::vector<std::array<std::int32_t, 3>> triangles;  ///< vertex indices a, b, c, normal into the drum
  std::vector<Eigen::Vector3d> normals;           ///< unit normal of each triangle (into the drum)
  /// neighbour[t][k]: the triangle across edge k of triangle t (edge k runs from corner k to corner (k+1) % 3);
  /// -1 on the mesh's open ends.
  std::vector<std::array<std::int32_t, 3>> neighbour;
  std::vector<std::int32_t> facet_of;             ///< facet of each triangle, 0 .. facets - 1, in order of first triangle
  std::int32_t facets = 0;
  /// Triangles of facet f: facet_triangles[facet_start[f] .. facet_start[f + 1]), ascending.
  std::vector<std::int32_t> facet_start, facet_triangles;
  /// Facets that touch vertex v: vertex_facets[vertex_start[v] .. vertex_start[v + 1]), ascending, unique.
  std::vector<std::int32_t> vertex_start, vertex_facets;
  double min_radius_m = 0;  ///< smallest distance of a point of the mesh (not only a vertex) from the axis. m
  double max_radius_m = 0;  ///< largest distance of a vertex from the axis. m
  double x_min_m = 0, x_max_m = 0;  ///< axial extent. m

  /// The triangles as coordinates (for STL, VTK and drawing).
  std::vector<Triangle> soup() const;
};

/// Welds vertices closer than 1e-9 of the mesh's size (STL repeats every vertex), builds the topology and the
/// facets, and checks the mesh as the header says. `source` names it in messages ("liner.stl"); an unmet check
/// throws InputError "SOURCE: triangle N: what is wrong; allowed: ...".
LinerMesh make_liner_mesh(const std::vector<Triangle>& soup, const LinerMeshLimits& limits, const std::string& source);

/// What a liner mesh of `scene` must meet: reach both end walls (+-slice/2) and no vertex beyond
/// kLinerRadiusAllowance R. The one rule for the scene loader (STL files), the wave liner and `millsim export liner`.
LinerMeshLimits liner_mesh_limits(const Scene& scene);

}  // namespace millsim
