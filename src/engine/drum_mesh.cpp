#include "engine/drum_mesh.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/liner_mesh.h"
#include "util/output.h"

namespace millsim {
namespace {

/// Two triangles of the rectangle p0 p1 p2 p3 (in order round it), wound so the normal points along `in`.
void quad(std::vector<Triangle>& out, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, const Eigen::Vector3d& p3,
          const Eigen::Vector3d& in) {
  Triangle t1{p0, p1, p2}, t2{p0, p2, p3};
  if (t1.normal().dot(in) < 0) t1 = {p0, p2, p1}, t2 = {p0, p3, p2};
  out.push_back(t1);
  out.push_back(t2);
}

}  // namespace

DrumMesh make_drum_mesh(const DrumGeometry& g, int segments) {
  DrumMesh m;
  // A box face: centre c, spanned by u (half extent hu) and v (half extent hv).
  auto face = [](std::vector<Triangle>& out, const Eigen::Vector3d& c, const Eigen::Vector3d& u, double hu, const Eigen::Vector3d& v, double hv,
                 const Eigen::Vector3d& in) { quad(out, c - hu * u - hv * v, c + hu * u - hv * v, c + hu * u + hv * v, c - hu * u + hv * v, in); };
  const Eigen::Vector3d ax = Eigen::Vector3d::UnitX();
  if (g.mesh) m.shell = g.mesh->soup();  // a mesh liner is the whole inner surface, lifters included
  for (const auto& b : g.staves) {
    const Eigen::Vector3d r = radial_dir(b.angle_rad), t = tangential_dir(b.angle_rad);
    face(m.shell, r * b.inner_radius_m(), ax, b.half_axial_m, t, b.half_tangential_m, -r);
  }
  for (const auto& b : g.lifters) {
    const Eigen::Vector3d r = radial_dir(b.angle_rad), t = tangential_dir(b.angle_rad), c = r * b.center_radius_m;
    // Top face (towards the axis), then the two sides (facing along +-t); the part of a side inside the
    // stave behind it is never reached and does no harm.
    face(m.lifters, c - b.half_radial_m * r, ax, b.half_axial_m, t, b.half_tangential_m, -r);
    face(m.lifters, c + b.half_tangential_m * t, ax, b.half_axial_m, r, b.half_radial_m, t);
    face(m.lifters, c - b.half_tangential_m * t, ax, b.half_axial_m, r, b.half_radial_m, -t);
  }
  const double rho = g.shell_corner_radius_m() + g.stave_thickness_m;
  for (int side : {-1, 1}) {
    const Eigen::Vector3d c(side * g.half_length_m, 0, 0), in(-side, 0, 0);
    for (int k = 0; k < segments; ++k) {
      const double a0 = 2 * std::numbers::pi * k / segments, a1 = 2 * std::numbers::pi * (k + 1) / segments;
      Triangle t{c, c + rho * radial_dir(a0), c + rho * radial_dir(a1)};
      if (t.normal().dot(in) < 0) std::swap(t.b, t.c);
      m.end_walls.push_back(t);
    }
  }
  return m;
}

DrumMesh posed(const DrumMesh& m, double phi) {
  const Eigen::Matrix3d rot = drum_rotation(phi);
  DrumMesh out = m;
  for (auto* part : {&out.shell, &out.lifters, &out.end_walls})
    for (Triangle& t : *part) t = Triangle{rot * t.a, rot * t.b, rot * t.c};
  return out;
}

void write_stl(const std::string& path, const std::string& name, const std::vector<Triangle>& tris) {
  AtomicFile f(path);
  f << "solid " << name << "\n";
  char buf[512];
  for (const auto& t : tris) {
    const Eigen::Vector3d n = t.normal();
    std::snprintf(
        buf, sizeof buf,
        "  facet normal %.9g %.9g %.9g\n    outer loop\n      vertex %.9g %.9g %.9g\n      vertex %.9g %.9g %.9g\n      vertex %.9g %.9g %.9g\n"
        "    endloop\n  endfacet\n",
        n.x(), n.y(), n.z(), t.a.x(), t.a.y(), t.a.z(), t.b.x(), t.b.y(), t.b.z(), t.c.x(), t.c.y(), t.c.z());
    f << buf;
  }
  f << "endsolid " << name << "\n";
  f.commit();
}

}  // namespace millsim
