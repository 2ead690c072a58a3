#include "charge/charge.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include "charge/settled_bed.h"
#include "util/error.h"
#include "util/random.h"

namespace millsim {
namespace {

double sphere_mass(double r, double rho) { return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

/// Ball radii of the slice: sampled until the mass is closest to the target.
std::vector<double> sample_ball_radii(const BallSpec& b, double target_kg, Rng& rng) {
  std::vector<double> radii;
  if (b.use_classes) {
    // Discrete classes: the count of each class follows its mass fraction exactly.
    double total_fraction = 0;
    for (const auto& c : b.classes) total_fraction += c.mass_fraction;
    for (const auto& c : b.classes) {
      const double m = sphere_mass(0.5 * c.diameter_m, b.density_kg_m3);
      const long n = std::lround(target_kg * c.mass_fraction / total_fraction / m);
      for (long i = 0; i < n; ++i) radii.push_back(0.5 * c.diameter_m);
    }
    // Mix the classes so the packing is not sorted by size.
    for (size_t i = radii.size(); i > 1; --i) std::swap(radii[i - 1], radii[rng.below(i)]);
    return radii;
  }
  // Uniform by number in [d_min, d_max]: draw until adding the next ball would overshoot more than stopping.
  double mass = 0;
  for (;;) {
    const double r = 0.5 * rng.uniform(b.diameter_min_m, b.diameter_max_m);
    const double m = sphere_mass(r, b.density_kg_m3);
    if (mass + m - target_kg > target_kg - mass) break;
    radii.push_back(r);
    mass += m;
  }
  return radii;
}

/// FCC lattice sites of nearest-neighbour distance `spacing` inside the free circle and slice,
/// for spheres of radius up to `r_max`, sorted from the bottom up.
std::vector<Eigen::Vector3d> lattice_sites(double spacing, double r_max, double free_r, double half_x) {
  std::vector<Eigen::Vector3d> sites;
  const double a = spacing * std::numbers::sqrt2;  // cubic cell edge
  const double rin = free_r - r_max;
  const double xin = half_x - r_max;
  if (rin <= 0 || xin < 0) return sites;
  const int nyz = static_cast<int>(std::ceil(rin / a)) + 1;
  const int nx = static_cast<int>(std::ceil(xin / a)) + 1;
  const Eigen::Vector3d basis[4] = {{0, 0, 0}, {0, 0.5, 0.5}, {0.5, 0, 0.5}, {0.5, 0.5, 0}};
  for (int i = -nx; i <= nx; ++i)
    for (int j = -nyz; j <= nyz; ++j)
      for (int k = -nyz; k <= nyz; ++k)
        for (const auto& bvec : basis) {
          Eigen::Vector3d p = a * (Eigen::Vector3d(i, j, k) + bvec);
          if (std::abs(p.x()) > xin) continue;
          if (std::hypot(p.y(), p.z()) > rin) continue;
          sites.push_back(p);
        }
  std::sort(sites.begin(), sites.end(), [](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
    if (p.z() != q.z()) return p.z() < q.z();
    if (p.y() != q.y()) return p.y() < q.y();
    return p.x() < q.x();
  });
  return sites;
}

/// Hash grid of placed spheres, to keep coal sites clear of balls.
class PlacedGrid {
 public:
  explicit PlacedGrid(double cell) : cell_(cell) {}
  void add(const Eigen::Vector3d& p, double r) { cells_[key(coord(p.x()), coord(p.y()), coord(p.z()))].push_back({p, r}); }
  bool clear(const Eigen::Vector3d& p, double r) const {
    const long c[3] = {coord(p.x()), coord(p.y()), coord(p.z())};
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find(key(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == cells_.end()) continue;
          for (const auto& e : it->second)
            if ((e.p - p).norm() < e.r + r) return false;
        }
    return true;
  }

 private:
  struct Entry {
    Eigen::Vector3d p;
    double r;
  };
  long coord(double v) const { return static_cast<long>(std::floor(v / cell_)); }
  static long long key(long i, long j, long k) { return ((i + 100000LL) * 200000LL + (j + 100000LL)) * 200000LL + (k + 100000LL); }
  double cell_;
  std::unordered_map<long long, std::vector<Entry>> cells_;
};

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}

}  // namespace

double free_radius(const MillSpec& mill) { return mill.radius_m - (mill.liner.lifters > 0 ? mill.liner.lifter_height_m : 0.0) - 1e-3; }

Charge build_charge(const Scene& s) {
  Charge ch;
  ChargeReport& rep = ch.report;
  Rng rng(s.run.seed);
  const double slice_share = s.run.slice_length_m / s.mill.length_m;
  const double half_x = 0.5 * s.run.slice_length_m - 1e-3;
  const double free_r = free_radius(s.mill);

  // Balls.
  rep.ball_target_kg = s.balls.load_kg * slice_share;
  std::vector<double> ball_r = sample_ball_radii(s.balls, rep.ball_target_kg, rng);
  if (ball_r.empty())
    throw InputError(s.where("charge.ball_load_kg") + ": charge.ball_load_kg: the slice holds no ball (" + fmt(rep.ball_target_kg) +
                     " kg); allowed: a load or slice that gives at least one ball");
  const double r_max = 0.5 * s.balls.largest_diameter_m();
  const double spacing = 2 * r_max * 1.01 + 1e-4;
  std::vector<Eigen::Vector3d> sites = lattice_sites(spacing, r_max, free_r, half_x);
  if (sites.size() < ball_r.size())
    throw InputError(s.where("charge.ball_load_kg") + ": charge.ball_load_kg: " + std::to_string(ball_r.size()) +
                     " balls do not fit in the loose initial packing (" + std::to_string(sites.size()) + " sites); allowed: a smaller load");
  PlacedGrid grid(spacing);
  double top = -s.mill.radius_m;
  for (size_t i = 0; i < ball_r.size(); ++i) {
    const double r = ball_r[i];
    // Small random shift inside the site's clearance, so the packing is not a perfect crystal.
    const double play = 0.5 * spacing - r - 1e-5;
    Eigen::Vector3d p = sites[i];
    for (int d = 0; d < 3; ++d) p[d] += play > 0 ? rng.uniform(-play, play) / std::sqrt(3.0) : 0.0;
    ch.particles.push_back({p, r, sphere_mass(r, s.balls.density_kg_m3), Species::Ball, Eigen::Vector3d::Zero()});
    grid.add(p, r);
    top = std::max(top, p.z() + r);
    rep.ball_mass_kg += ch.particles.back().mass_kg;
    rep.ball_diameter_mean_m += 2 * r;
  }
  rep.balls = static_cast<int>(ball_r.size());
  rep.ball_diameter_mean_m /= rep.balls;
  rep.ball_bulk_m3 = s.balls.bulk_volume_m3() * slice_share;

  // Coal (only when the scene has a [charge.coal] section).
  rep.bed = static_bed_at_fill(s, s.coal.present ? s.coal.fill_fraction : 0.0);
  if (s.coal.present && s.coal.fill_fraction > 0) {
    const double rc = s.coal.radius_m;
    const double mc = sphere_mass(rc, s.coal.density_kg_m3);
    rep.coal_bulk_m3 = rep.bed.coal_bulk_m3 * slice_share;
    rep.coal_target_kg = rep.coal_bulk_m3 * (1 - s.coal.bed_porosity) * s.coal.density_kg_m3;
    const long n = std::lround(rep.coal_target_kg / mc);
    const double cspacing = 2 * rc * 1.01 + 1e-4;
    std::vector<Eigen::Vector3d> csites = lattice_sites(cspacing, rc, free_r, half_x);
    // Coal is stacked on the balls (the paper's Eq. (1) model): sites from the balls' top layer upward
    // first; only when those run out (a mill filled towards its axis), the free sites among the balls.
    const double z_from = sites[ball_r.size() - 1].z() - 0.5 * spacing;
    long placed = 0;
    for (int pass = 0; pass < 2 && placed < n; ++pass)
      for (const auto& p : csites) {
        if (placed == n) break;
        if ((pass == 0) != (p.z() >= z_from)) continue;
        if (!grid.clear(p, rc + 1e-5)) continue;
        ch.particles.push_back({p, rc, mc, Species::Coal, Eigen::Vector3d::Zero()});
        grid.add(p, rc);
        top = std::max(top, p.z() + rc);
        ++placed;
      }
    if (placed < n)
      throw InputError(s.where("charge.coal.fill_pct") + ": charge.coal.fill_pct: " + std::to_string(n) +
                       " coal particles do not fit in the loose initial packing (" + std::to_string(placed) +
                       " placed); allowed: a lower fill level or larger coal radius");
    rep.coal = static_cast<int>(placed);
    rep.coal_mass_kg = placed * mc;
  }
  rep.initial_top_z_m = top;
  if (!s.run.bed.empty()) apply_settled_bed(s, ch);
  return ch;
}

}  // namespace millsim
