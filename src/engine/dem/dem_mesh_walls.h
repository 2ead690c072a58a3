// DemMeshWalls: a mesh liner (engine/liner_mesh.h) as walls of the DEM engine. Each facet (a planar patch of the
// mesh) is one wall: a sphere touches it at the facet's closest point, with one contact and one tangential history
// however many triangles the facet is cut into. A contact on a facet's boundary (an edge or corner shared with
// other facets) is the mesh's, not the facet's: it counts only when every facet at that edge or corner has the
// same closest point (the centre lies in the edge's or corner's own region, not in front of a neighbouring face),
// and then only once, for the lowest-numbered of those facets. So a sphere on a flat patch cut into triangles,
// in a concave corner (two faces: two contacts) or on a convex edge (one contact) gets the contacts a box of the
// same shape gives it. Faces are one-sided: a centre up to one radius behind a face is pushed back out along
// the face's normal; edges and corners act only from the front.
// Near walls come from a uniform grid in the drum's frame (cells of the largest reach) listing the facets
// within reach of each cell.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "engine/dem/wall_hit.h"
#include "engine/liner_mesh.h"

namespace millsim {

class DemMeshWalls {
 public:
  DemMeshWalls() = default;
  /// The facets of `mesh`; max_reach_m is the largest particle radius plus the skin (sizes the grid). m
  DemMeshWalls(std::shared_ptr<const LinerMesh> mesh, double max_reach_m);

  int size() const { return mesh_ ? mesh_->facets : 0; }
  /// Drum angle phi as (cos phi, sin phi); points turn into the drum frame by it.
  void set_angle(double cos_phi, double sin_phi) { cos_ = cos_phi, sin_ = sin_phi; }
  /// Contact of facet f with a sphere of radius r centred at x (mill frame, m).
  bool touch(int f, const Eigen::Vector3d& x, double r, WallHit& hit) const;
  /// Calls f(facet) for every facet closer than reach (m) to x, in ascending order.
  template <class F>
  void near(const Eigen::Vector3d& x, double reach_m, F&& f) const;
  double min_radius_m() const { return mesh_ ? mesh_->min_radius_m : 0; }
  double max_radius_m() const { return mesh_ ? mesh_->max_radius_m : 0; }

 private:
  struct Closest {
    Eigen::Vector3d q;  // closest point, drum frame. m
    double d2 = 0;      // squared distance. m^2
    int tri = -1;       // triangle
    int region = 0;     // 0 face; 1 + k edge k (corner k to k + 1); 4 + k corner k
  };
  Closest closest_on_facet(int f, const Eigen::Vector3d& xd) const;
  Eigen::Vector3d to_drum(const Eigen::Vector3d& x) const { return {x.x(), cos_ * x.y() - sin_ * x.z(), sin_ * x.y() + cos_ * x.z()}; }
  Eigen::Vector3d to_mill(const Eigen::Vector3d& v) const { return {v.x(), cos_ * v.y() + sin_ * v.z(), -sin_ * v.y() + cos_ * v.z()}; }
  int cell_of(const Eigen::Vector3d& xd) const;

  std::shared_ptr<const LinerMesh> mesh_;
  double cos_ = 1, sin_ = 0;
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();  // the grid's lowest corner, drum frame. m
  double cell_ = 1;                                // cell edge. m
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<std::int32_t> cell_start_, cell_facet_;  // facets within reach of each cell, ascending
};

template <class F>
void DemMeshWalls::near(const Eigen::Vector3d& x, double reach, F&& f) const {
  if (!mesh_) return;
  const Eigen::Vector3d xd = to_drum(x);
  const int c = cell_of(xd);
  if (c < 0) return;
  for (std::int32_t m = cell_start_[size_t(c)]; m < cell_start_[size_t(c) + 1]; ++m) {
    const int facet = cell_facet_[size_t(m)];
    if (closest_on_facet(facet, xd).d2 < reach * reach) f(facet);
  }
}

}  // namespace millsim
