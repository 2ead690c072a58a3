#include "engine/dem/dem_contact_model.h"

#include <algorithm>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <sstream>

#include "engine/engine.h"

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

double linear_peak_overlap(double gamma) {
  // x(t) = v/omega0 times: e^(-g t) sin(s t)/s (g < 1, s = sqrt(1 - g^2)), t e^(-t) (g = 1), e^(-g t) sinh(s t)/s
  // (g > 1, s = sqrt(g^2 - 1)); the deepest overlap where x' = 0 (before the no-attraction clamp acts).
  if (gamma <= 0) return 1.0;
  if (std::abs(gamma - 1) < 1e-9) return std::exp(-1.0);
  if (gamma < 1) {
    const double sq = std::sqrt(1 - gamma * gamma), t = std::atan2(sq, gamma) / sq;
    return std::exp(-gamma * t) * std::sin(sq * t) / sq;
  }
  const double sq = std::sqrt(gamma * gamma - 1), t = std::atanh(sq / gamma) / sq;
  return std::exp(-gamma * t) * std::sinh(sq * t) / sq;
}

HertzResponse hertz_response(double alpha) {
  // X'' = -X^1.5 - alpha X^(1/4) X' from X = 0, X' = 1; RK4 in T until the force X^1.5 + alpha X^(1/4) X'
  // reaches zero on the way out (X' < 0), the crossing interpolated linearly within the last step.
  constexpr double h = 1e-4;
  const auto force = [alpha](double x, double u) {
    const double xp = x > 0 ? x : 0.0, q = std::sqrt(std::sqrt(xp));
    return xp * std::sqrt(xp) + alpha * q * u;
  };
  double x = 0, u = 1, t = 0, peak = 0, f_prev = 0;
  HertzResponse r;
  for (int n = 0; n < 10000000; ++n) {
    const double k1x = u, k1u = -force(x, u);
    const double k2x = u + 0.5 * h * k1u, k2u = -force(x + 0.5 * h * k1x, u + 0.5 * h * k1u);
    const double k3x = u + 0.5 * h * k2u, k3u = -force(x + 0.5 * h * k2x, u + 0.5 * h * k2u);
    const double k4x = u + h * k3u, k4u = -force(x + h * k3x, u + h * k3u);
    const double x1 = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x), u1 = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    const double f1 = force(x1, u1);
    peak = std::max(peak, x1);
    if (u1 < 0 && (f1 <= 0 || x1 <= 0)) {
      // The force (or the overlap) reached zero within this step.
      const double s = f1 <= 0 ? f_prev / (f_prev - f1) : x / (x - x1);
      r.duration = t + s * h;
      r.restitution = -(u + s * (u1 - u));
      r.peak = peak;
      return r;
    }
    x = x1, u = u1, t += h, f_prev = f1;
  }
  r.duration = t, r.restitution = -u, r.peak = peak;
  return r;
}

double hertz_damping_for_restitution(double e) {
  e = std::clamp(e, kDemMinRestitution, 1.0);
  if (e >= 1.0) return 0.0;
  static std::mutex mutex;
  static std::map<double, double> memo;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = memo.find(e); it != memo.end()) return it->second;
  }
  // Restitution falls monotonically with alpha: bisection to 1e-10 relative.
  double lo = 0.0, hi = 1.0;
  while (hertz_response(hi).restitution > e) hi *= 2;
  while (hi - lo > 1e-10 * hi) {
    const double mid = 0.5 * (lo + hi);
    (hertz_response(mid).restitution > e ? lo : hi) = mid;
  }
  const double alpha = 0.5 * (lo + hi);
  const std::lock_guard<std::mutex> lock(mutex);
  memo[e] = alpha;
  return alpha;
}

double ContactLaw::duration_s(double m_kg, double kn, double v_m_s) const {
  if (force_law == DemForceLaw::Linear) return duration_scaled * std::sqrt(m_kg / kn);
  // t_c = T x0 / v, x0 = (m v^2 / K)^(2/5).
  return duration_scaled * std::pow(m_kg * v_m_s * v_m_s / kn, 0.4) / v_m_s;
}

double ContactLaw::peak_overlap_m(double m_kg, double kn, double v_m_s) const {
  if (force_law == DemForceLaw::Linear) return peak_scaled * v_m_s * std::sqrt(m_kg / kn);
  return peak_scaled * std::pow(m_kg * v_m_s * v_m_s / kn, 0.4);
}

namespace {

/// Effective modulus E* and shear modulus G* of two materials (Hertz, Mindlin). Pa
struct PairModuli {
  double e_star = 0, g_star = 0;
};
PairModuli pair_moduli(const MaterialSpec& a, const MaterialSpec& b) {
  const double ga = a.youngs_modulus_Pa / (2 * (1 + a.poisson_ratio)), gb = b.youngs_modulus_Pa / (2 * (1 + b.poisson_ratio));
  PairModuli p;
  p.e_star = 1 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_Pa + (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus_Pa);
  p.g_star = 1 / ((2 - a.poisson_ratio) / ga + (2 - b.poisson_ratio) / gb);
  return p;
}

/// The particles of one species in the charge: how many, their smallest and mean mass and radius.
struct SpeciesFacts {
  double count = 0, mass_sum = 0, min_mass = std::numeric_limits<double>::infinity(), min_radius = std::numeric_limits<double>::infinity();
  double mean_mass = 0, ref_radius = 0;  // kg; the radius of a sphere of the mean mass, m
};
using ChargeFacts = std::array<SpeciesFacts, kSpeciesCount>;

/// Mean and smallest particle of each species in the charge; a species the charge lacks takes a particle
/// of the scene's nominal size (its pair types are then never used).
ChargeFacts charge_facts(const Scene& s, const Charge& c) {
  ChargeFacts sp{};
  for (const auto& p : c.particles) {
    SpeciesFacts& f = sp[static_cast<int>(p.species)];
    f.count += 1;
    f.mass_sum += p.mass_kg;
    f.min_mass = std::min(f.min_mass, p.mass_kg);
    f.min_radius = std::min(f.min_radius, p.radius_m);
  }
  const double r_ball = 0.25 * (s.balls.smallest_diameter_m() + s.balls.largest_diameter_m());
  // The coal's: the radius of its mean particle mass.
  const double r_coal = std::cbrt(3 / (4 * std::numbers::pi * s.coal.density_kg_m3 * s.coal.particles_per_kg()));
  const std::array<double, kSpeciesCount> nominal_r = {r_ball, r_coal};
  const std::array<double, kSpeciesCount> density = {s.balls.density_kg_m3, s.coal.density_kg_m3};
  for (int k = 0; k < kSpeciesCount; ++k) {
    SpeciesFacts& f = sp[size_t(k)];
    const double nominal_mass = 4.0 / 3 * std::numbers::pi * std::pow(nominal_r[size_t(k)], 3) * density[size_t(k)];
    f.mean_mass = f.count > 0 ? f.mass_sum / f.count : nominal_mass;
    f.ref_radius = std::cbrt(3 * f.mean_mass / (4 * std::numbers::pi * density[size_t(k)]));
  }
  return sp;
}

/// The two sides of a pair type: species a and species b, or species a and a wall (b = -1).
struct PairSides {
  int a = 0, b = -1;
};
PairSides pair_sides(PairType pt) {
  switch (pt) {
    case PairType::BallBall:
      return {0, 0};
    case PairType::BallCoal:
      return {0, 1};
    case PairType::CoalCoal:
      return {1, 1};
    case PairType::BallWall:
    case PairType::BallEnd:
      return {0, -1};
    case PairType::CoalWall:
    case PairType::CoalEnd:
      return {1, -1};
  }
  return {};
}

double reduced(double a, double b) { return a * b / (a + b); }

/// The law's restitution, friction and rolling lever from the scene's coefficients, and its dashpot and
/// scaled response (duration, peak overlap) for that restitution.
void set_response(ContactLaw& L, const PairCoefficients& pc, bool hertz) {
  L.force_law = hertz ? DemForceLaw::HertzMindlin : DemForceLaw::Linear;
  L.restitution = std::clamp(pc.restitution, kDemMinRestitution, 1.0);
  L.friction = pc.friction;
  L.rolling_m = pc.rolling_friction_m;
  if (hertz) {
    L.damping_factor = hertz_damping_for_restitution(L.restitution);
    const HertzResponse hr = hertz_response(L.damping_factor);
    L.duration_scaled = hr.duration;
    L.peak_scaled = hr.peak;
  } else {
    L.gamma = damping_ratio_for_restitution(L.restitution);
    L.damping_factor = 2 * L.gamma;
    L.duration_scaled = clamped_duration_omega0(L.gamma);
    L.peak_scaled = linear_peak_overlap(L.gamma);
  }
}

/// The law's stiffness coefficients for sides p of the pair type (L.ref_mass_kg and L.duration_scaled set).
void set_stiffness(ContactLaw& L, const Scene& s, PairSides p, bool hertz, bool modulus) {
  const DemSettings& d = s.engine.dem;
  if (modulus) {
    const std::array<const MaterialSpec*, kSpeciesCount> material = {&s.materials.ball, &s.materials.coal};
    const PairModuli pm = pair_moduli(*material[size_t(p.a)], p.b < 0 ? s.materials.liner : *material[size_t(p.b)]);
    L.effective_modulus_Pa = pm.e_star;
    if (hertz) {
      L.geometry = StiffnessGeometry::Hertz;
      L.kn_coeff = 4.0 / 3.0 * pm.e_star;
      L.kt_coeff = 8 * pm.g_star;
      L.ct_over_cn = std::sqrt(L.kt_coeff / (1.5 * L.kn_coeff));
    } else {
      L.geometry = StiffnessGeometry::LinearModulus;
      L.kn_coeff = std::numbers::pi * pm.e_star;
      L.kt_coeff = d.tangential_ratio * L.kn_coeff;
    }
  } else {
    L.geometry = StiffnessGeometry::Uniform;
    L.kn_coeff = d.stiffness == DemStiffness::Constant ? d.stiffness_N_m
                                                        : L.ref_mass_kg * L.duration_scaled * L.duration_scaled / (d.contact_time_s * d.contact_time_s);
    L.kt_coeff = d.tangential_ratio * L.kn_coeff;
  }
  if (!hertz) L.ct_over_cn = std::sqrt(2.0 / 7.0 * d.tangential_ratio);
}

/// Keeps in t the shortest contact of pair type pt if the charge can form it: that of its two lightest
/// (smallest) partners at the fastest impact.
void note_shortest(ContactTable& t, PairType pt, PairSides p, const ChargeFacts& sp) {
  const int a = p.a, b = p.b;
  if (sp[size_t(a)].count == 0 || (b >= 0 && sp[size_t(b)].count < (a == b ? 2 : 1))) return;
  const ContactLaw& L = t.law[size_t(pt)];
  const double m_min = b < 0 ? sp[size_t(a)].min_mass : reduced(sp[size_t(a)].min_mass, sp[size_t(b)].min_mass);
  const double r_a = sp[size_t(a)].min_radius, r_b = b < 0 ? 0.0 : sp[size_t(b)].min_radius;
  const double kn = L.kn_coeff * (b < 0 ? L.wall_geometry(r_a) : L.pair_geometry(r_a, r_b));
  const double tc = L.duration_s(m_min, kn, t.impact_speed_m_s);
  if (tc < t.shortest_duration_s) {
    t.shortest_duration_s = tc;
    t.shortest_pair = pt;
    t.shortest_peak_overlap_rel = L.peak_overlap_m(m_min, kn, t.impact_speed_m_s) / (b < 0 ? r_a : std::min(r_a, r_b));
  }
}

/// The stiffness rule in words, for the engine's facts.
std::string stiffness_rule(const DemSettings& d, bool hertz, bool modulus) {
  std::ostringstream o;
  if (hertz)
    o << "Hertz-Mindlin from [materials]: K_n = 4/3 E* sqrt(R*), K_t = 8 G* sqrt(R*), Tsuji dashpot for the pair type's restitution";
  else if (modulus)
    o << "k_n = pi E* min(r_i, r_j)^2 / (r_i + r_j) (a wall: pi E* r) from [materials]";
  else if (d.stiffness == DemStiffness::Constant)
    o << "k_n = engine.dem.stiffness_N_m = " << d.stiffness_N_m << " N/m for every contact";
  else
    o << "k_n = m*_ref (omega0 t_c)^2 / t_c^2 with t_c = engine.dem.contact_time_s = " << d.contact_time_s
      << " s and m*_ref from the species' mean masses";
  return o.str();
}

}  // namespace

ContactTable make_contact_table(const Scene& s, const Charge& c) {
  const ChargeFacts sp = charge_facts(s, c);
  const DemSettings& d = s.engine.dem;
  const bool hertz = d.contact_law == DemContactLaw::HertzMindlin;
  const bool modulus = hertz || d.stiffness == DemStiffness::Modulus;
  ContactTable t;
  t.impact_speed_m_s = physical_speed_bound(s) + s.mill.speed_rad_s * s.mill.radius_m;
  t.shortest_duration_s = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kPairTypeCount; ++i) {
    const PairType pt = static_cast<PairType>(i);
    const PairSides p = pair_sides(pt);
    ContactLaw& L = t.law[size_t(i)];
    set_response(L, s.contact[pt], hertz);
    // The reference contact: mean-mass partners of the pair type.
    L.ref_mass_kg = p.b < 0 ? sp[size_t(p.a)].mean_mass : reduced(sp[size_t(p.a)].mean_mass, sp[size_t(p.b)].mean_mass);
    set_stiffness(L, s, p, hertz, modulus);
    const double ra = sp[size_t(p.a)].ref_radius;
    L.ref_kn = L.kn_coeff * (p.b < 0 ? L.wall_geometry(ra) : L.pair_geometry(ra, sp[size_t(p.b)].ref_radius));
    note_shortest(t, pt, p, sp);
  }
  if (!std::isfinite(t.shortest_duration_s)) t.shortest_duration_s = d.contact_time_s;  // no particles
  t.stiffness_rule = stiffness_rule(d, hertz, modulus);
  return t;
}

}  // namespace millsim
