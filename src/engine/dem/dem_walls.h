// DemWalls: the drum as the DEM engine sees it. The staves and lifter bars of DrumGeometry are boxes
// turning with the drum (exact sphere-box contacts), or a mesh liner's facets (dem_mesh_walls.h); the end walls
// are the planes x = -l/2 and x = +l/2.
// Angle bins fixed in the drum name the boxes a particle at a given shell angle can reach, and
// WallList keeps, per particle, the walls within its radius + skin (a Verlet list for walls).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/dem/compressed_rows.h"
#include "engine/dem/dem_mesh_walls.h"
#include "engine/dem/wall_hit.h"

#include "engine/drum_geometry.h"

namespace millsim {

class DemWalls {
 public:
  /// The walls of `geometry`; max_reach_m is the largest particle radius plus the skin (sizes the bins). m
  DemWalls(const DrumGeometry& geometry, double max_reach_m);

  /// Number of walls: boxes (staves, then lifters), a mesh liner's facets, then the end walls x = -l/2 and x = +l/2.
  int size() const { return shell_walls() + 2; }
  /// Shell (staves, lifters, mesh facets) or end wall.
  WallKind kind(int w) const { return w < shell_walls() ? WallKind::Shell : WallKind::EndWall; }
  /// Turns the walls to drum angle phi (rad, positive in the direction of rotation).
  void set_angle(double phi_rad);
  /// Contact of wall w with a sphere of radius r centred at x (m): true and the hit when they overlap.
  bool touch(int w, const Eigen::Vector3d& x, double r, WallHit& hit) const;
  /// Calls f(w) for every wall closer than reach (m) to x, in ascending w.
  template <class F>
  void near(const Eigen::Vector3d& x, double reach_m, F&& f) const;
  /// Largest distance of a wall point from the axis: a drum rotation by dphi moves a wall by at most this x dphi. m
  double max_radius_m() const { return max_radius_; }

 private:
  struct Box {
    double ty, tz, ry, rz;  // tangential and radial unit directions (y, z) at drum angle 0
    double rho;             // distance of the centre from the axis. m
    double hx, ht, hr;      // half extents: axial, tangential, radial. m
  };
  bool touch_box(const Box& b, const Eigen::Vector3d& x, double r, WallHit& hit) const;
  int shell_walls() const { return int(box_.size()) + mesh_.size(); }
  int bin_of(double y_drum, double z_drum) const;

  std::vector<Box> box_;
  DemMeshWalls mesh_;
  double half_length_ = 0;
  double min_inner_ = 0;  // smallest distance of a box's inner face or the mesh from the axis. m
  double max_radius_ = 0;
  double cos_ = 1, sin_ = 0;
  int bins_ = 1;
  std::vector<std::int32_t> bin_start_, bin_box_;  // boxes reachable from each angle bin, ascending
};

/// Per-particle rows of the walls within r_i + skin at the last build (compressed rows, like NeighborList).
class WallList {
 public:
  /// Rebuilds the rows for centres x and radii r (m) with the walls at their current angle. prev_row[i]:
  /// the index particle i had at the previous build (nullptr: the same), for previous_entry().
  void build(const DemWalls& walls, const std::vector<Eigen::Vector3d>& x, const std::vector<double>& radius_m, double skin_m,
             const std::vector<std::int32_t>* prev_row, int threads);
  std::size_t size() const { return wall_.size(); }
  std::int32_t row_begin(int i) const { return row_start_[i]; }
  std::int32_t row_end(int i) const { return row_start_[i + 1]; }
  /// Wall of entry k.
  std::int32_t wall(std::int32_t k) const { return wall_[k]; }
  /// Particle of each entry (the row it is in).
  const std::int32_t* owners() const { return owner_.data(); }
  /// For each entry of the last build, the entry of the same particle and wall before (-1 if it is new).
  const std::vector<std::int32_t>& previous_entry() const { return previous_; }

 private:
  std::vector<std::int32_t> row_start_, wall_, old_row_start_, old_wall_, previous_, owner_;
  RowScratch scratch_;
};

template <class F>
void DemWalls::near(const Eigen::Vector3d& x, double reach, F&& f) const {
  WallHit h;
  const double rho_min = min_inner_ - reach;  // closer to the axis no box or facet is within reach
  if (rho_min <= 0 || x.y() * x.y() + x.z() * x.z() > rho_min * rho_min) {
    // Drum-frame position; the angle bin names the boxes within reach of this shell angle.
    const double yd = cos_ * x.y() - sin_ * x.z(), zd = sin_ * x.y() + cos_ * x.z();
    const int b = bin_of(yd, zd);
    for (std::int32_t m = bin_start_[b]; m < bin_start_[b + 1]; ++m)
      if (touch_box(box_[bin_box_[m]], x, reach, h)) f(bin_box_[m]);
    const int nb = int(box_.size());
    mesh_.near(x, reach, [&](int facet) { f(nb + facet); });
  }
  const int ns = shell_walls();
  if (x.x() + half_length_ < reach) f(ns);
  if (half_length_ - x.x() < reach) f(ns + 1);
}

}  // namespace millsim
