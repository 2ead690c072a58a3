#include "scene/scene_size.h"

#include <cmath>
#include <numbers>

#include "scene/static_bed.h"

namespace millsim {
namespace {

double sphere_mass(double r, double rho) { return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

}  // namespace

double SceneSize::memory_bytes(EngineKind engine) const {
  const double per_particle = engine == EngineKind::Bullet ? 10e3 : 1.3e3;
  return 60e6 + per_particle * particles() + 24.0 * lattice_sites;
}

double lattice_scan_count(double r_max, double free_r, double half_x) {
  // As build_charge's lattice_sites(): 4 sites per cubic cell over (2 nx + 1) (2 nyz + 1)^2 cells.
  const double spacing = 2 * r_max * 1.01 + 1e-4;
  const double a = spacing * std::numbers::sqrt2;
  const double rin = free_r - r_max, xin = half_x - r_max;
  if (!(rin > 0) || !(xin >= 0)) return 0;
  const double nyz = std::ceil(rin / a) + 1, nx = std::ceil(xin / a) + 1;
  return 4 * (2 * nx + 1) * (2 * nyz + 1) * (2 * nyz + 1);
}

SceneSize estimate_scene_size(const Scene& s) {
  SceneSize z;
  const double slice_share = s.run.slice_length_m / s.mill.length_m;
  const double ball_kg = s.balls.load_kg * slice_share;
  const auto& b = s.balls;
  if (!b.size_table.empty()) {
    z.balls = ball_kg * table_particles_per_kg(b.size_table, b.density_kg_m3);
  } else if (b.use_classes) {
    double total = 0;
    for (const auto& c : b.classes) total += c.mass_fraction;
    for (const auto& c : b.classes)
      if (total > 0) z.balls += ball_kg * c.mass_fraction / total / sphere_mass(0.5 * c.diameter_m, b.density_kg_m3);
  } else {
    // Uniform by number in [d0, d1]: the mean mass is rho pi/6 E[d^3], E[d^3] = (d1^4 - d0^4) / (4 (d1 - d0)).
    const double d0 = b.diameter_min_m, d1 = b.diameter_max_m;
    const double ed3 = d1 > d0 ? (std::pow(d1, 4) - std::pow(d0, 4)) / (4 * (d1 - d0)) : d0 * d0 * d0;
    z.balls = ball_kg / (b.density_kg_m3 * std::numbers::pi / 6 * ed3);
  }
  const double free_r = s.mill.radius_m - (s.mill.liner.lifters > 0 ? s.mill.liner.lifter_height_m : 0.0) - 1e-3;
  const double half_x = 0.5 * s.run.slice_length_m - 1e-3;
  z.lattice_sites = lattice_scan_count(0.5 * b.largest_diameter_m(), free_r, half_x);
  if (s.coal.present && s.coal.fill_fraction > 0) {
    const StaticBed bed = static_bed_at_fill(s, s.coal.fill_fraction);
    const double coal_kg = bed.coal_bulk_m3 * slice_share * (1 - s.coal.bed_porosity) * s.coal.density_kg_m3;
    z.coal = coal_kg * s.coal.particles_per_kg();
    // The builder scans a lattice per size class (one for one size).
    const SizeTable t = s.coal.sizes();
    if (t.empty())
      z.lattice_sites += lattice_scan_count(s.coal.radius_m, free_r, half_x);
    else
      for (const SizeClass& c : size_classes(t)) z.lattice_sites += lattice_scan_count(0.5 * c.diameter_hi_m, free_r, half_x);
  }
  return z;
}

}  // namespace millsim
