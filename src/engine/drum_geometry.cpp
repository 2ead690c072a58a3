#include "engine/drum_geometry.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "engine/liner_mesh.h"
#include "engine/liner_profile.h"

namespace millsim {

double DrumGeometry::shell_corner_radius_m() const {
  if (mesh) return mesh->max_radius_m;
  return staves.empty() ? radius_m : radius_m / std::cos(std::numbers::pi / staves.size());
}

std::vector<Eigen::Vector4d> DrumGeometry::mesh_section() const {
  std::vector<Eigen::Vector4d> out;
  if (!mesh) return out;
  for (const auto& t : mesh->triangles) {
    // The points where the triangle's edges cross x = 0 (an edge in the plane gives its ends).
    Eigen::Vector2d cut[3];
    int n = 0;
    for (int k = 0; k < 3 && n < 3; ++k) {
      const Eigen::Vector3d& p = mesh->vertices[size_t(t[size_t(k)])];
      const Eigen::Vector3d& q = mesh->vertices[size_t(t[size_t((k + 1) % 3)])];
      if ((p.x() <= 0) != (q.x() <= 0)) {
        const double s = p.x() / (p.x() - q.x());
        cut[n++] = {p.y() + s * (q.y() - p.y()), p.z() + s * (q.z() - p.z())};
      }
    }
    if (n == 2) out.emplace_back(cut[0].x(), cut[0].y(), cut[1].x(), cut[1].y());
  }
  return out;
}

Eigen::Matrix3d DrumGeometry::box_rotation(const DrumBox& b, double phi) {
  const double a = b.angle_rad + phi;
  Eigen::Matrix3d m;
  m.col(0) = Eigen::Vector3d::UnitX();
  m.col(1) = tangential_dir(a);
  m.col(2) = radial_dir(a);
  return m;
}

Eigen::Vector3d DrumGeometry::box_center(const DrumBox& b, double phi) { return b.center_radius_m * radial_dir(b.angle_rad + phi); }

DrumGeometry make_drum_geometry(const Scene& s) {
  DrumGeometry g;
  g.radius_m = s.mill.radius_m;
  g.half_length_m = 0.5 * s.run.slice_length_m;
  g.stave_thickness_m = s.mill.stave_thickness_m;
  // Walls reach a little past the end walls so that no corner of the slice is open.
  const double half_axial = g.half_length_m + 0.5 * s.mill.stave_thickness_m;
  const auto& L = s.mill.liner;
  if (L.kind == LinerKind::Stl) {
    g.mesh = L.mesh;
    if (!g.mesh) throw std::logic_error("make_drum_geometry: an stl liner without its mesh (the scene loader reads it)");
    return g;
  }
  if (L.kind == LinerKind::Wave) {
    g.mesh = std::make_shared<const LinerMesh>(
        make_liner_mesh(extrude_profile(wave_profile(s.mill.radius_m, L.wave_count, L.wave_amplitude_m, L.wave_segments), half_axial),
                        liner_mesh_limits(s),
                        "the wave liner"));
    return g;
  }
  const int n = s.mill.shell_staves;
  const double R = s.mill.radius_m;
  // Staves extend 2 % past the polygon's corners so that neighbours overlap and leave no seam.
  const double half_w = 1.02 * R * std::tan(std::numbers::pi / n);
  for (int i = 0; i < n; ++i) {
    DrumBox b;
    b.kind = DrumBox::Stave;
    b.angle_rad = 2 * std::numbers::pi * i / n;
    b.half_radial_m = 0.5 * s.mill.stave_thickness_m;
    b.center_radius_m = R + b.half_radial_m;
    b.half_tangential_m = half_w;
    b.half_axial_m = half_axial;
    g.staves.push_back(b);
  }
  for (int k = 0; k < L.lifters; ++k) {
    DrumBox b;
    b.kind = DrumBox::Lifter;
    // Lifters sit between stave centres so a bar never straddles a stave seam asymmetrically.
    b.angle_rad = 2 * std::numbers::pi * (k + 0.5) / L.lifters;
    // From the bar's face at R - h out to 1 cm into the stave (no gap under the bar).
    const double r_in = R - L.lifter_height_m, r_out = R + std::min(0.01, 0.5 * s.mill.stave_thickness_m);
    b.half_radial_m = 0.5 * (r_out - r_in);
    b.center_radius_m = 0.5 * (r_out + r_in);
    b.half_tangential_m = 0.5 * L.lifter_width_m;
    b.half_axial_m = half_axial;
    g.lifters.push_back(b);
  }
  return g;
}

}  // namespace millsim
