#include "charge/charge.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include "charge/settled_bed.h"
#include "engine/liner_mesh.h"
#include "util/error.h"
#include "util/random.h"

namespace millsim {
namespace {

double sphere_mass(double r, double rho) { return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

/// Radii from the size classes of a table, each class's mass met as closely as whole particles meet it
/// (drawn until one more would overshoot its share more than stopping short), then mixed so that the packing
/// is not sorted by size; each class's target into `report`.
std::vector<double> sample_table_radii(const SizeTable& table, double density_kg_m3, double target_kg, Rng& rng,
                                       std::vector<SizeClassReport>& report) {
  std::vector<double> radii;
  for (const SizeClass& c : size_classes(table)) {
    const double target = target_kg * c.mass_fraction;
    double built = 0;
    for (;;) {
      const double d = class_diameter_m(c, rng.uniform(0.0, 1.0));
      const double m = sphere_mass(0.5 * d, density_kg_m3);
      if (built + m - target > target - built) break;
      radii.push_back(0.5 * d);
      built += m;
    }
    report.push_back({c.diameter_lo_m, c.diameter_hi_m, c.mass_fraction, target, 0, 0});  // what it got: count_classes
  }
  for (size_t i = radii.size(); i > 1; --i) std::swap(radii[i - 1], radii[rng.below(i)]);
  return radii;
}

/// The class [lo, hi] of a particle of radius r: the first that holds it (a particle on a shared end in the
/// lower); -1 for none.
int class_index(double r, const std::vector<SizeClassReport>& classes) {
  for (size_t c = 0; c < classes.size(); ++c)
    if (2 * r >= classes[c].diameter_lo_m * (1 - 1e-12) && 2 * r <= classes[c].diameter_hi_m * (1 + 1e-12)) return int(c);
  return -1;
}

/// What the classes got: the particles of `species` in each class.
void count_classes(const std::vector<Particle>& particles, Species species, std::vector<SizeClassReport>& report) {
  for (auto& r : report) r.built_kg = 0, r.count = 0;
  for (const Particle& p : particles) {
    if (p.species != species) continue;
    if (const int c = class_index(p.radius_m, report); c >= 0) report[size_t(c)].built_kg += p.mass_kg, ++report[size_t(c)].count;
  }
}

/// Ball radii of the slice: sampled until the mass is closest to the target; the classes into `report`.
std::vector<double> sample_ball_radii(const BallSpec& b, double target_kg, Rng& rng, std::vector<SizeClassReport>& report) {
  std::vector<double> radii;
  if (!b.size_table.empty()) return sample_table_radii(b.size_table, b.density_kg_m3, target_kg, rng, report);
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
    for (const auto& c : b.classes)
      report.push_back({c.diameter_m, c.diameter_m, c.mass_fraction / total_fraction, target_kg * c.mass_fraction / total_fraction, 0, 0});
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
  report.push_back({b.diameter_min_m, b.diameter_max_m, 1.0, target_kg, 0, 0});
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

/// The radius within which the builder places particles: 1 mm inside the liner's innermost point.
double free_radius(const MillSpec& mill) {
  const auto& L = mill.liner;
  switch (L.kind) {
    case LinerKind::Bars:
      return mill.radius_m - (L.lifters > 0 ? L.lifter_height_m : 0.0) - 1e-3;
    case LinerKind::Wave:
      return mill.radius_m - L.wave_amplitude_m - 1e-3;
    case LinerKind::Stl:
      if (!L.mesh) throw std::logic_error("free_radius: an stl liner without its mesh (the scene loader reads it)");
      return L.mesh->min_radius_m - 1e-3;
  }
  return mill.radius_m;
}

namespace {

/// The balls on the lowest FCC sites of nearest-neighbour distance `spacing`, each shifted at random inside its
/// site's clearance so the packing is not a perfect crystal. Returns the z of the ball region's top
/// (the highest used site plus half a spacing). m
double place_balls(const Scene& s, const std::vector<double>& ball_r, const std::vector<Eigen::Vector3d>& sites, double spacing,
                   Rng& rng, Charge& ch, PlacedGrid& grid, double& top) {
  for (size_t i = 0; i < ball_r.size(); ++i) {
    const double r = ball_r[i];
    const double play = 0.5 * spacing - r - 1e-5;
    Eigen::Vector3d p = sites[i];
    for (int d = 0; d < 3; ++d) p[d] += play > 0 ? rng.uniform(-play, play) / std::sqrt(3.0) : 0.0;
    ch.particles.push_back({p, r, sphere_mass(r, s.balls.density_kg_m3), Species::Ball, Eigen::Vector3d::Zero()});
    grid.add(p, r);
    top = std::max(top, p.z() + r);
  }
  return sites[ball_r.size() - 1].z() + 0.5 * spacing;
}

/// The coal sites clear of the placed balls below z_top (the gaps of the ball region), bottom up.
std::vector<Eigen::Vector3d> coal_gaps_below(const std::vector<Eigen::Vector3d>& csites, double rc, double z_top, const PlacedGrid& grid) {
  std::vector<Eigen::Vector3d> gaps;
  for (const auto& p : csites) {
    if (p.z() >= z_top) break;  // csites are sorted by z
    if (grid.clear(p, rc + 1e-5)) gaps.push_back(p);
  }
  return gaps;
}

/// What the ball and coal steps of one slice's packing share.
struct Packing {
  const Scene& s;
  std::vector<double> ball_r;             ///< ball radii, in placing order. m
  double r_max = 0;                       ///< largest ball radius the scene allows. m
  double base_spacing = 0;                ///< the closest loose ball lattice's nearest-neighbour distance. m
  double free_r = 0;                      ///< radius of the free circle (free_radius). m
  double half_x = 0;                      ///< half the slice less a clearance. m
  long n_coal = 0;                        ///< coal particles of the slice
  std::vector<double> coal_r;             ///< their radii, in placing order. m
  double rc_max = 0;                      ///< the largest coal radius (the coal lattice's). m
  std::vector<Eigen::Vector3d> csites;    ///< coal lattice sites, bottom up. m
};

/// The ball lattice's sites at `spacing`; throws InputError when the balls do not fit.
std::vector<Eigen::Vector3d> ball_sites(const Packing& k, double spacing) {
  std::vector<Eigen::Vector3d> sites = lattice_sites(spacing, k.r_max, k.free_r, k.half_x);
  if (sites.size() < k.ball_r.size()) {
    const bool spread = spacing > k.base_spacing;
    throw InputError(k.s.where("charge.ball_load_kg") + ": charge.ball_load_kg: " + std::to_string(k.ball_r.size()) +
                     " balls do not fit in the loose initial packing (" + std::to_string(sites.size()) + " sites" +
                     (spread ? ", spread " + fmt(spacing / k.base_spacing) + " x for the premixed coal" : std::string()) +
                     "); allowed: a smaller load" + (spread ? " or charge.coal.placement = \"stacked\"" : ""));
  }
  return sites;
}

/// Premixed: the smallest spread of the ball lattice (in steps of 2 %) whose gaps hold all the coal, as its
/// spacing. Each trial places the balls from a copy of the generator, so the charge depends on the seed alone.
double premixed_spacing(const Packing& k, const Rng& rng) {
  constexpr double kMaxSpread = 2.0;
  for (double f = 1.0; f <= kMaxSpread; f += 0.02) {
    const double spacing = f * k.base_spacing;
    Rng trial = rng;
    Charge scratch;
    PlacedGrid grid(spacing);
    double top = 0;
    const double z_top = place_balls(k.s, k.ball_r, ball_sites(k, spacing), spacing, trial, scratch, grid, top);
    if (static_cast<long>(coal_gaps_below(k.csites, k.rc_max, z_top, grid).size()) >= k.n_coal) return spacing;
  }
  throw InputError(k.s.where("charge.coal.placement") + ": charge.coal.placement: premixed: " + std::to_string(k.n_coal) +
                   " coal particles do not fit among the balls even with their lattice spread " + fmt(kMaxSpread) +
                   " x; allowed: \"stacked\", a lower fill level or a smaller coal radius");
}

/// Premixed coal: a random choice of n of the gaps among the balls (the rest stay empty), so the coal is mixed
/// through the whole ball bed at any fill level, not filled into its lowest gaps; kept in bottom-up order.
std::vector<Eigen::Vector3d> premixed_coal(const std::vector<Eigen::Vector3d>& gaps, long n, Rng& rng) {
  std::vector<size_t> pick(gaps.size());
  for (size_t i = 0; i < pick.size(); ++i) pick[i] = i;
  n = std::min<long>(n, static_cast<long>(pick.size()));
  for (long i = 0; i < n; ++i) std::swap(pick[i], pick[i + rng.below(pick.size() - i)]);
  pick.resize(n);
  std::sort(pick.begin(), pick.end());
  std::vector<Eigen::Vector3d> at;
  for (const size_t i : pick) at.push_back(gaps[i]);
  return at;
}

/// Stacked coal (the paper's Eq. (1) model): sites from z_from (the balls' top layer) upward first; only when
/// those run out (a mill filled towards its axis), the free sites among the balls.
std::vector<Eigen::Vector3d> stacked_coal(const std::vector<Eigen::Vector3d>& csites, long n, double rc, double z_from, PlacedGrid& grid) {
  std::vector<Eigen::Vector3d> at;
  for (int pass = 0; pass < 2 && static_cast<long>(at.size()) < n; ++pass)
    for (const auto& p : csites) {
      if (static_cast<long>(at.size()) == n) break;
      if ((pass == 0) != (p.z() >= z_from)) continue;
      if (!grid.clear(p, rc + 1e-5)) continue;
      at.push_back(p);
      grid.add(p, rc);
    }
  return at;
}

/// Coal radii of one size class (in their drawn, mixed order), and the class's largest radius (the lattice's). m
struct CoalGroup {
  double r_max = 0;
  std::vector<double> radii;
};

/// The coal radii by class, the coarsest class first (one group for one size).
std::vector<CoalGroup> coal_groups(const std::vector<double>& radii, const std::vector<SizeClassReport>& classes) {
  std::vector<CoalGroup> g(classes.size());
  for (size_t c = 0; c < classes.size(); ++c) g[c].r_max = 0.5 * classes[c].diameter_hi_m;
  for (const double r : radii)
    if (const int c = class_index(r, classes); c >= 0) g[size_t(c)].radii.push_back(r);
  std::reverse(g.begin(), g.end());
  return g;
}

}  // namespace

Charge build_charge(const Scene& s) {
  Charge ch;
  ChargeReport& rep = ch.report;
  Rng rng(s.run.seed);
  const double slice_share = s.run.slice_length_m / s.mill.length_m;
  Packing k{s};
  k.half_x = 0.5 * s.run.slice_length_m - 1e-3;
  k.free_r = free_radius(s.mill);

  // Balls.
  rep.ball_target_kg = s.balls.load_kg * slice_share;
  k.ball_r = sample_ball_radii(s.balls, rep.ball_target_kg, rng, rep.ball_classes);
  if (k.ball_r.empty())
    throw InputError(s.where("charge.ball_load_kg") + ": charge.ball_load_kg: the slice holds no ball (" + fmt(rep.ball_target_kg) +
                     " kg); allowed: a load or slice that gives at least one ball");
  k.r_max = 0.5 * s.balls.largest_diameter_m();
  k.base_spacing = 2 * k.r_max * 1.01 + 1e-4;

  const bool coal = s.coal.present && s.coal.fill_fraction > 0;
  const bool premixed = coal && s.coal.placement == CoalPlacement::Premixed;
  rep.bed = static_bed_at_fill(s, s.coal.present ? s.coal.fill_fraction : 0.0);
  if (coal) {
    rep.coal_bulk_m3 = rep.bed.coal_bulk_m3 * slice_share;
    rep.coal_target_kg = rep.coal_bulk_m3 * (1 - s.coal.bed_porosity) * s.coal.density_kg_m3;
    if (const SizeTable t = s.coal.sizes(); !t.empty()) {
      k.coal_r = sample_table_radii(t, s.coal.density_kg_m3, rep.coal_target_kg, rng, rep.coal_classes);
    } else {
      const double rc = s.coal.radius_m;
      k.coal_r.assign(size_t(std::lround(rep.coal_target_kg / sphere_mass(rc, s.coal.density_kg_m3))), rc);
      rep.coal_classes.push_back({2 * rc, 2 * rc, 1.0, rep.coal_target_kg, 0, 0});
    }
    k.n_coal = long(k.coal_r.size());
    k.rc_max = 0.5 * s.coal.largest_diameter_m();
    k.csites = lattice_sites(2 * k.rc_max * 1.01 + 1e-4, k.rc_max, k.free_r, k.half_x);
  }

  const double spacing = premixed ? premixed_spacing(k, rng) : k.base_spacing;
  const std::vector<Eigen::Vector3d> sites = ball_sites(k, spacing);
  PlacedGrid grid(spacing);
  double top = -s.mill.radius_m;
  const double z_ball_top = place_balls(s, k.ball_r, sites, spacing, rng, ch, grid, top);
  for (const Particle& p : ch.particles) {
    rep.ball_mass_kg += p.mass_kg;
    rep.ball_diameter_mean_m += 2 * p.radius_m;
  }
  rep.balls = static_cast<int>(k.ball_r.size());
  rep.ball_diameter_mean_m /= rep.balls;
  rep.ball_bulk_m3 = s.balls.bulk_volume_m3() * slice_share;
  rep.ball_spread = spacing / k.base_spacing;

  // Coal (only when the scene has a [charge.coal] section).
  if (coal) {
    // Class by class from the coarsest, each on a lattice of its own size (one lattice for one size): a
    // lattice of the largest sphere's holds too little of a wide distribution's mass.
    long placed = 0;
    const double z_from = sites[k.ball_r.size() - 1].z() - 0.5 * spacing;
    for (const CoalGroup& g : coal_groups(k.coal_r, rep.coal_classes)) {
      const std::vector<Eigen::Vector3d> lattice =
          g.r_max == k.rc_max ? k.csites : lattice_sites(2 * g.r_max * 1.01 + 1e-4, g.r_max, k.free_r, k.half_x);
      const long n = long(g.radii.size());
      std::vector<Eigen::Vector3d> coal_at;
      if (premixed) {
        coal_at = premixed_coal(coal_gaps_below(lattice, g.r_max, z_ball_top, grid), n, rng);
        for (size_t i = 0; i < coal_at.size(); ++i) grid.add(coal_at[i], g.radii[i]);
      } else {
        coal_at = stacked_coal(lattice, n, g.r_max, z_from, grid);
      }
      for (size_t i = 0; i < coal_at.size(); ++i) {
        const double rc = g.radii[i], mc = sphere_mass(rc, s.coal.density_kg_m3);
        ch.particles.push_back({coal_at[i], rc, mc, Species::Coal, Eigen::Vector3d::Zero()});
        top = std::max(top, coal_at[i].z() + rc);
        rep.coal_mass_kg += mc;
      }
      placed += long(coal_at.size());
    }
    if (placed < k.n_coal)
      throw InputError(s.where("charge.coal.fill_pct") + ": charge.coal.fill_pct: " + std::to_string(k.n_coal) +
                       " coal particles do not fit in the loose initial packing (" + std::to_string(placed) +
                       " placed); allowed: a lower fill level or larger coal radius");
    rep.coal = static_cast<int>(placed);
  }
  rep.initial_top_z_m = top;
  if (!s.run.bed.empty()) apply_settled_bed(s, ch);
  // The classes of the particles the charge holds (a settled bed's own, when it starts from one).
  count_classes(ch.particles, Species::Ball, rep.ball_classes);
  count_classes(ch.particles, Species::Coal, rep.coal_classes);
  return ch;
}

}  // namespace millsim
