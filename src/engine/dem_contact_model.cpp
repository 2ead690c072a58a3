#include "engine/dem_contact_model.h"

#include <algorithm>
#include <limits>
#include <numbers>
#include <sstream>

namespace millsim {
namespace {

// With theta = acos(gamma) (gamma < 1) or u = acosh(gamma) (gamma > 1) the clamped oscillator has
// omega0 t_c = 2 theta / sin(theta) = 2 u / sinh(u) and ln e = -2 theta cot(theta) = -2 u coth(u); both
// tend to 2 and -2 at critical damping.
double log_restitution(double gamma) {
  if (gamma <= 0) return 0.0;
  if (std::abs(gamma - 1) < 1e-9) return -2.0;
  if (gamma < 1) {
    const double th = std::acos(gamma);
    return -2 * th * std::cos(th) / std::sin(th);
  }
  const double u = std::acosh(gamma);
  return -2 * u * std::cosh(u) / std::sinh(u);
}

}  // namespace

double clamped_restitution(double gamma) { return std::exp(log_restitution(gamma)); }

double clamped_duration_omega0(double gamma) {
  if (gamma <= 0) return std::numbers::pi;
  if (std::abs(gamma - 1) < 1e-9) return 2.0;
  if (gamma < 1) {
    const double th = std::acos(gamma);
    return 2 * th / std::sin(th);
  }
  const double u = std::acosh(gamma);
  return 2 * u / std::sinh(u);
}

double damping_ratio_for_restitution(double e) {
  e = std::clamp(e, kDemMinRestitution, 1.0);
  if (e >= 1.0) return 0.0;
  // ln e falls monotonically with gamma: bisection to round-off.
  const double target = std::log(e);
  double lo = 0.0, hi = 1.0;
  while (log_restitution(hi) > target) hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (log_restitution(mid) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

ContactTable make_contact_table(const Scene& s, const Charge& c) {
  // Mean and smallest mass of each species in the charge; a species the charge lacks takes the mass of
  // a particle of the scene's nominal size (its pair types are then never used).
  std::array<double, kSpeciesCount> sum{}, min_mass{}, count{};
  min_mass.fill(std::numeric_limits<double>::infinity());
  for (const auto& p : c.particles) {
    const int k = static_cast<int>(p.species);
    sum[k] += p.mass_kg;
    count[k] += 1;
    min_mass[k] = std::min(min_mass[k], p.mass_kg);
  }
  const double r_ball = 0.25 * (s.balls.smallest_diameter_m() + s.balls.largest_diameter_m());
  const std::array<double, kSpeciesCount> nominal = {4.0 / 3 * std::numbers::pi * std::pow(r_ball, 3) * s.balls.density_kg_m3,
                                                     4.0 / 3 * std::numbers::pi * std::pow(s.coal.radius_m, 3) * s.coal.density_kg_m3};
  std::array<double, kSpeciesCount> mean{};
  for (int k = 0; k < kSpeciesCount; ++k) mean[k] = count[k] > 0 ? sum[k] / count[k] : nominal[k];
  auto reduced = [](double a, double b) { return a * b / (a + b); };

  const DemSettings& d = s.engine.dem;
  ContactTable t;
  t.shortest_duration_s = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kPairTypeCount; ++i) {
    const PairType pt = static_cast<PairType>(i);
    // The two sides of the pair type: species a and species b, or species a and a wall (b = -1).
    int a = 0, b = -1;
    switch (pt) {
      case PairType::BallBall:
        a = 0, b = 0;
        break;
      case PairType::BallCoal:
        a = 0, b = 1;
        break;
      case PairType::CoalCoal:
        a = 1, b = 1;
        break;
      case PairType::BallWall:
      case PairType::BallEnd:
        a = 0;
        break;
      case PairType::CoalWall:
      case PairType::CoalEnd:
        a = 1;
        break;
    }
    const PairCoefficients& pc = s.contact[pt];
    ContactLaw& L = t.law[i];
    L.restitution = std::clamp(pc.restitution, kDemMinRestitution, 1.0);
    L.gamma = damping_ratio_for_restitution(L.restitution);
    L.omega0_tc = clamped_duration_omega0(L.gamma);
    L.ref_mass_kg = b < 0 ? mean[a] : reduced(mean[a], mean[b]);
    L.kn_N_m = d.stiffness_N_m > 0 ? d.stiffness_N_m : L.ref_mass_kg * L.omega0_tc * L.omega0_tc / (d.contact_time_s * d.contact_time_s);
    L.kt_N_m = d.tangential_ratio * L.kn_N_m;
    L.ct_over_cn = std::sqrt(2.0 / 7.0 * d.tangential_ratio);
    L.friction = pc.friction;
    L.rolling_m = pc.rolling_friction_m;
    // The shortest contact of this pair type is the one of the two lightest partners.
    if (count[a] == 0 || (b >= 0 && count[b] == 0)) continue;
    const double m_min = b < 0 ? min_mass[a] : reduced(min_mass[a], min_mass[b]);
    const double tc = L.duration_s(m_min);
    if (tc < t.shortest_duration_s) {
      t.shortest_duration_s = tc;
      t.shortest_pair = pt;
    }
  }
  if (!std::isfinite(t.shortest_duration_s)) t.shortest_duration_s = d.contact_time_s;  // no particles
  std::ostringstream o;
  if (d.stiffness_N_m > 0)
    o << "k_n = engine.dem.stiffness_N_m = " << d.stiffness_N_m << " N/m for every pair type";
  else
    o << "k_n = m*_ref (omega0 t_c)^2 / t_c^2 with t_c = engine.dem.contact_time_s = " << d.contact_time_s
      << " s and m*_ref from the species' mean masses";
  t.stiffness_rule = o.str();
  return t;
}

}  // namespace millsim
