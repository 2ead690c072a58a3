#include "engine/dem/dem_walls.h"

#include <omp.h>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace millsim {

DemWalls::DemWalls(const DrumGeometry& g, double max_reach) : half_length_(g.half_length_m) {
  min_inner_ = g.radius_m;
  auto add = [&](const DrumBox& d) {
    const Eigen::Vector3d t = tangential_dir(d.angle_rad), r = radial_dir(d.angle_rad);
    box_.push_back(Box{t.y(), t.z(), r.y(), r.z(), d.center_radius_m, d.half_axial_m, d.half_tangential_m, d.half_radial_m});
    min_inner_ = std::min(min_inner_, d.inner_radius_m());
    max_radius_ = std::max(max_radius_, std::hypot(d.center_radius_m + d.half_radial_m, d.half_tangential_m));
  };
  for (const auto& d : g.staves) add(d);
  for (const auto& d : g.lifters) add(d);
  if (g.mesh) {
    mesh_ = DemMeshWalls(g.mesh, max_reach);
    min_inner_ = std::min(min_inner_, mesh_.min_radius_m());
    max_radius_ = std::max(max_radius_, mesh_.max_radius_m());
  }

  // Angle bins: a point within s = max_reach of a box lies within atan((w + s) / (r_in - s)) of the box's
  // centre direction (w its tangential half width, r_in its inner face's distance from the axis).
  bins_ = std::max<int>(16, 8 * int(g.staves.size()));
  const double two_pi = 2 * std::numbers::pi, width = two_pi / bins_;
  std::vector<std::vector<std::int32_t>> lists(bins_);
  for (size_t k = 0; k < box_.size(); ++k) {
    const DrumBox& d = k < g.staves.size() ? g.staves[k] : g.lifters[k - g.staves.size()];
    const double inner = d.inner_radius_m() - max_reach;
    const double half = inner > 0 ? std::atan((d.half_tangential_m + max_reach) / inner) : std::numbers::pi;
    if (2 * half + 4 * width >= two_pi) {
      for (auto& l : lists) l.push_back(std::int32_t(k));
      continue;
    }
    // Shell angle a maps to bin floor((a + pi) / width), the angle of atan2(-y, -z) in (-pi, pi]; one
    // bin more on each side covers the rounding of angles near a bin edge.
    const int b0 = int(std::floor((d.angle_rad - half + std::numbers::pi) / width));
    const int b1 = int(std::floor((d.angle_rad + half + std::numbers::pi) / width));
    for (int b = b0 - 1; b <= b1 + 1; ++b) lists[((b % bins_) + bins_) % bins_].push_back(std::int32_t(k));
  }
  bin_start_.assign(bins_ + 1, 0);
  for (int b = 0; b < bins_; ++b) {
    std::sort(lists[b].begin(), lists[b].end());
    lists[b].erase(std::unique(lists[b].begin(), lists[b].end()), lists[b].end());
    bin_start_[b + 1] = bin_start_[b] + std::int32_t(lists[b].size());
    bin_box_.insert(bin_box_.end(), lists[b].begin(), lists[b].end());
  }
}

void DemWalls::set_angle(double phi) {
  cos_ = std::cos(phi);
  sin_ = std::sin(phi);
  mesh_.set_angle(cos_, sin_);
}

int DemWalls::bin_of(double yd, double zd) const {
  const double a = std::atan2(-yd, -zd);
  const double u = (a + std::numbers::pi) / (2 * std::numbers::pi) * bins_;
  if (!(u >= 0)) return 0;  // non-finite: any bin (the run's health check reports the particle)
  return std::min(bins_ - 1, int(u));
}

bool DemWalls::touch_box(const Box& b, const Eigen::Vector3d& x, double r, WallHit& hit) const {
  // Drum frame (the lab frame turned back by phi), then the box's axial, tangential, radial axes.
  const double yd = cos_ * x.y() - sin_ * x.z(), zd = sin_ * x.y() + cos_ * x.z();
  const Eigen::Vector3d q(x.x(), b.ty * yd + b.tz * zd, b.ry * yd + b.rz * zd - b.rho);
  const Eigen::Vector3d h(b.hx, b.ht, b.hr);
  Eigen::Vector3d c = q.cwiseMax(-h).cwiseMin(h);
  Eigen::Vector3d nl;
  const Eigen::Vector3d diff = q - c;
  const double d2 = diff.squaredNorm();
  if (d2 > 0) {
    // Centre outside the box: the closest point is on its surface.
    if (d2 >= r * r) return false;
    const double d = std::sqrt(d2);
    nl = diff / d;
    hit.overlap_m = r - d;
  } else {
    // Centre inside the box: out through the nearest face.
    const Eigen::Vector3d depth = h - q.cwiseAbs();
    int a = 0;
    depth.minCoeff(&a);
    const double s = q[a] >= 0 ? 1.0 : -1.0;
    nl.setZero();
    nl[a] = s;
    c[a] = s * h[a];
    hit.overlap_m = r + depth[a];
  }
  // Back to the drum frame, then to the lab frame.
  const double py = c.y() * b.ty + (c.z() + b.rho) * b.ry, pz = c.y() * b.tz + (c.z() + b.rho) * b.rz;
  const double ny = nl.y() * b.ty + nl.z() * b.ry, nz = nl.y() * b.tz + nl.z() * b.rz;
  hit.point = {c.x(), cos_ * py + sin_ * pz, -sin_ * py + cos_ * pz};
  hit.normal = {nl.x(), cos_ * ny + sin_ * nz, -sin_ * ny + cos_ * nz};
  return true;
}

bool DemWalls::touch(int w, const Eigen::Vector3d& x, double r, WallHit& hit) const {
  const int nb = int(box_.size()), ns = shell_walls();
  if (w < nb) return touch_box(box_[w], x, r, hit);
  if (w < ns) return mesh_.touch(w - nb, x, r, hit);
  // End walls: the plane x = -l/2 (normal +x) and x = +l/2 (normal -x).
  const double side = w == ns ? -1.0 : 1.0;
  const double gap = half_length_ - side * x.x();
  if (gap >= r) return false;
  hit.point = {side * half_length_, x.y(), x.z()};
  hit.normal = {-side, 0.0, 0.0};
  hit.overlap_m = r - gap;
  return true;
}

void WallList::build(const DemWalls& walls, const std::vector<Eigen::Vector3d>& x, const std::vector<double>& radius, double skin,
                     const std::vector<std::int32_t>* prev_row, int threads) {
  const int n = int(x.size());
  std::swap(row_start_, old_row_start_);
  std::swap(wall_, old_wall_);
  // Rows into per-thread buffers (near() lists walls in ascending order), as in NeighborList::build.
  build_rows(n, threads, scratch_, row_start_, wall_,
             [&](int i, std::vector<std::int32_t>& buf) { walls.near(x[i], radius[i] + skin, [&](int w) { buf.push_back(w); }); });
  map_previous_entries(old_row_start_, old_wall_, row_start_, wall_, prev_row, threads, previous_);
  fill_row_owners(row_start_, owner_, threads);
}

}  // namespace millsim
