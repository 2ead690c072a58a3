#include "engine/liner_profile.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "engine/liner_mesh.h"
#include "scene/shell_angle.h"

namespace millsim {
namespace {

Eigen::Vector2d yz(const Eigen::Vector3d& v) { return {v.y(), v.z()}; }

/// Shell angle (from C, in the direction of rotation) of a point (y, z), in [0, 2 pi).
double shell_angle(const Eigen::Vector2d& p) { return shell_theta_deg(p.x(), p.y()) * std::numbers::pi / 180; }

}  // namespace

LinerProfile bars_profile(const DrumGeometry& g) {
  const int n = int(g.staves.size());
  if (n < 3) throw std::logic_error("bars_profile: a drum of fewer than 3 staves");
  const double R = g.radius_m;
  // A stave's inner face is the line p . r_j = R (r_j the radial direction of stave j); the faces meet at the
  // polygon's corners, halfway between the staves' directions.
  std::vector<Eigen::Vector2d> face_dir(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) face_dir[size_t(j)] = yz(radial_dir(g.staves[size_t(j)].angle_rad));
  struct Anchor {
    double angle;                       // where the entry lies round the shell. rad
    std::vector<Eigen::Vector2d> points;  // its corners in the order of increasing shell angle
  };
  std::vector<Anchor> anchors;
  for (int j = 0; j < n; ++j) {
    const double a = std::numbers::pi * (2 * j + 1) / n;
    anchors.push_back({a, {R / std::cos(std::numbers::pi / n) * yz(radial_dir(a))}});
  }
  std::vector<std::pair<double, double>> spans;  // angles of each bar's two exits from the polygon
  for (const DrumBox& b : g.lifters) {
    const Eigen::Vector2d r = yz(radial_dir(b.angle_rad)), t = yz(tangential_dir(b.angle_rad));
    const double r_in = b.inner_radius_m(), r_out = b.center_radius_m + b.half_radial_m;
    Anchor bar{b.angle_rad, {}};
    Eigen::Vector2d exits[2];
    for (int side = 0; side < 2; ++side) {
      const double s = side == 0 ? -b.half_tangential_m : b.half_tangential_m;
      const Eigen::Vector2d corner = r_in * r + s * t;
      // The side face runs outward from the top corner along r until it leaves the polygon (the first face crossed).
      double lambda = std::numeric_limits<double>::infinity();
      for (const auto& d : face_dir) {
        const double rate = r.dot(d);
        if (rate > 1e-12) lambda = std::min(lambda, (R - corner.dot(d)) / rate);
      }
      if (!(lambda >= 0) || r_in + lambda > r_out)
        throw std::logic_error("bars_profile: a lifter bar does not reach the stave faces (a gap under the bar)");
      exits[side] = corner + lambda * r;
      if (side == 0) bar.points = {exits[0], corner};
      else bar.points.insert(bar.points.end(), {corner, exits[1]});
    }
    spans.emplace_back(shell_angle(exits[0]), shell_angle(exits[1]));
    anchors.push_back(std::move(bar));
  }
  // Polygon corners under a bar are not on the surface.
  auto under_a_bar = [&](double a) {
    for (const auto& [lo, hi] : spans) {
      const double from_lo = std::remainder(a - lo, 2 * std::numbers::pi), width = std::remainder(hi - lo, 2 * std::numbers::pi);
      if (from_lo > 0 && from_lo < width) return true;
    }
    return false;
  };
  std::erase_if(anchors, [&](const Anchor& x) { return x.points.size() == 1 && under_a_bar(x.angle); });
  for (auto& x : anchors) x.angle = std::fmod(std::fmod(x.angle, 2 * std::numbers::pi) + 2 * std::numbers::pi, 2 * std::numbers::pi);
  std::stable_sort(anchors.begin(), anchors.end(), [](const Anchor& a, const Anchor& b) { return a.angle < b.angle; });
  LinerProfile p;
  for (const auto& x : anchors) p.insert(p.end(), x.points.begin(), x.points.end());
  return p;
}

LinerProfile wave_profile(double R, int waves, double A, int segments) {
  LinerProfile p;
  const int m = waves * segments;
  for (int k = 0; k < m; ++k) {
    const double a = 2 * std::numbers::pi * k / m;
    p.push_back((R - 0.5 * A * (1 - std::cos(waves * a))) * yz(radial_dir(a)));
  }
  return p;
}

std::vector<Triangle> liner_triangles(const DrumGeometry& g) {
  if (g.mesh) return g.mesh->soup();
  if (g.staves.empty()) throw std::logic_error("liner_triangles: a drum without staves or mesh");
  return extrude_profile(bars_profile(g), g.staves.front().half_axial_m);
}

std::vector<Triangle> extrude_profile(const LinerProfile& p, double h) {
  // The interior lies on the right of the direction of travel when the polygon runs clockwise in (y, z)
  // (negative signed area), as increasing shell angle does; on the left otherwise.
  double area2 = 0;
  for (size_t k = 0; k < p.size(); ++k) {
    const auto& u = p[k];
    const auto& v = p[(k + 1) % p.size()];
    area2 += u.x() * v.y() - v.x() * u.y();
  }
  const double side = area2 < 0 ? 1.0 : -1.0;
  std::vector<Triangle> out;
  out.reserve(2 * p.size());
  for (size_t k = 0; k < p.size(); ++k) {
    const Eigen::Vector2d& u = p[k];
    const Eigen::Vector2d& v = p[(k + 1) % p.size()];
    const Eigen::Vector2d d = v - u;
    const Eigen::Vector3d in(0, side * d.y(), -side * d.x());
    const Eigen::Vector3d a(-h, u.x(), u.y()), b(-h, v.x(), v.y()), c(h, v.x(), v.y()), e(h, u.x(), u.y());
    Triangle t1{a, b, c}, t2{a, c, e};
    if (t1.normal().dot(in) < 0) t1 = {a, c, b}, t2 = {a, e, c};
    out.push_back(t1);
    out.push_back(t2);
  }
  return out;
}

}  // namespace millsim
