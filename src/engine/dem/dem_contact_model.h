// DemContactModel: the force laws of the spring-dashpot DEM engine and their parameterisation.
//
// Normal (linear, the default): a linear spring and dashpot, F_n = k_n delta - c_n v_n (v_n > 0 separating), with no attraction:
// F_n is clamped at 0, so a contact ends when the dashpot would pull, before the overlap is gone. The
// clamp changes restitution and duration against the textbook half-period formulas (e = 0.3 set with
// gamma = -ln e / sqrt(pi^2 + ln^2 e) would give e = 0.397 and a contact 23 % shorter), so the damping
// ratio and stiffness are solved for the clamped oscillator (Schwager & Poeschel 2007): with
// omega0 = sqrt(k_n / m*) and gamma = c_n / (2 sqrt(m* k_n)) < 1, the force ends at
//   omega0 t_c = (pi - 2 asin gamma) / sqrt(1 - gamma^2)     and the restitution is  e = exp(-gamma omega0 t_c);
// for gamma > 1 (e < exp(-2)), with roots r1,2 = -gamma +- sqrt(gamma^2 - 1):
//   omega0 t_c = ln(r2 / r1) / sqrt(gamma^2 - 1)             and  e = (r1 / r2) exp(r1 omega0 t_c).
// Both depend on gamma only, so c_n = 2 gamma sqrt(m* k_n) per contact gives every contact (any mass
// ratio and stiffness) exactly the restitution e of its pair type.
//
// Stiffness (make_contact_table): from the materials and each contact's radii, k_n = pi E* min(r_i, r_j)^2 /
// (r_i + r_j), a wall pi E* r (engine.dem.stiffness = "modulus"); or one value per pair type, from a contact
// time of mean-mass partners ("contact_time") or given ("constant").
//
// Hertz-Mindlin (engine.dem.contact_law = "hertz_mindlin"): F_n = K_n sqrt(delta) delta - alpha sqrt(m* K_n)
// delta^(1/4) v_n, clamped at 0, K_n = 4/3 E* sqrt(R*), and the tangential spring's stiffness K_t sqrt(delta),
// K_t = 8 G* sqrt(R*), c_t = sqrt(S_t / S_n) c_n (S: the tangent stiffnesses). In scaled form the clamped contact
// depends on alpha alone (hertz_response), which is solved for the pair type's restitution. contact_force
// takes K_n, K_t and the prefactor alpha sqrt(m* K_n) and applies the overlap's factors itself.
//
// Tangential: a spring with history (carried across steps, rotated into the current tangent plane keeping
// its length), k_t = tangential_ratio k_n, and a dashpot with the normal damping ratio,
// c_t = 2 gamma sqrt(m*_t k_t) with m*_t = 2/7 m* (a tangential impulse J at the contact point of a solid
// sphere changes that point's velocity by 7/2 J / m). Capped by Coulomb friction mu F_n; when sliding the
// spring is reset to the cap (k_t |xi| = mu F_n, no dashpot part). With the default ratio 2/7 the
// tangential and normal oscillators have the same frequency and damping ratio, so a sticking oblique
// impact reverses the contact-point tangential velocity to exactly -e times its incoming value.
//
// Rolling resistance (rolling_friction_m > 0): a torque mu_r F_n against the relative rolling angular
// velocity, limited to what stops that relative rolling within one step for the inertia_eff given (the
// engine gives each contact the particles' inertia shared among their contacts).
//
// Dissipation (contact_force<true>, for outputs.collision_spectrum): the energy a contact removes from the
// charge in a step is -F_d . u dt - M_r . (omega_i - omega_j) dt + the spring energy a Coulomb step lets go,
// with F_d the force's dissipative part (out.dissipative) and u, omega the end-of-step velocities, which the
// engine has only after the step's last half kick (the leapfrog changes the kinetic energy by exactly F . u dt
// with those; the predicted velocities the dashpots use would overstate a contact's loss by ~(omega0 dt)^2 / 2):
//   normal      F_d = (F_n - k_n delta) n: the dashpot's -w c_n v_n, or, while the no-attraction clamp holds
//               F_n at 0, -k_n delta n (the spring energy the clamp lets go);
//   tangential  sticking: F_d = the dashpot's -w c_t u_t; capped by Coulomb: F_d = F_t (the friction work) and
//               out.spring_release_J = minus the change of the spring's energy k_t |xi|^2 / 2 over the step;
//   rolling     M_r = out.rolling.
// A contact that separates with a spring left loses its energy k_t |xi|^2 / 2 too (the engine adds it).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "charge/charge.h"
#include "scene/scene.h"

namespace millsim {

/// Smallest restitution the model runs with: without attraction a spring-dashpot contact needs an
/// infinite damping ratio for e = 0, so e below this is run as this value (overdamped, gamma = 4.6). 1
inline constexpr double kDemMinRestitution = 0.01;

/// Restitution of a no-attraction linear spring-dashpot contact of damping ratio gamma. 1
double clamped_restitution(double gamma);
/// omega0 times the duration of a no-attraction contact of damping ratio gamma (first touch until the
/// force reaches zero). 1
double clamped_duration_omega0(double gamma);
/// Damping ratio that gives restitution e (e clamped to [kDemMinRestitution, 1]). 1
double damping_ratio_for_restitution(double e);
/// omega0 / v times the deepest overlap of a linear contact of damping ratio gamma met at speed v. 1
double linear_peak_overlap(double gamma);

/// The Hertz-Mindlin normal law with a Tsuji dashpot, F = K delta^1.5 + alpha sqrt(m* K) delta^(1/4) d(delta)/dt,
/// no attraction, scaled: delta = X x0, t = T x0 / v with x0 = (m* v^2 / K)^(2/5) turns it into
/// X'' = -X^1.5 - alpha X^(1/4) X', X(0) = 0, X'(0) = 1: restitution, duration and deepest overlap depend on
/// alpha only (Tsuji et al. 1992). Integrated numerically (RK4, T step 1e-4, the end interpolated).
struct HertzResponse {
  double restitution = 1;  ///< -X' when the force reaches zero. 1
  double duration = 0;     ///< T at that moment: t_c = duration x0 / v. 1
  double peak = 0;         ///< largest X: delta_max = peak x0. 1
};
HertzResponse hertz_response(double alpha);
/// The alpha that gives restitution e (e clamped to [kDemMinRestitution, 1]); memoised. 1
double hertz_damping_for_restitution(double e);

/// The normal force law (engine.dem.contact_law).
enum class DemForceLaw : std::uint8_t { Linear, HertzMindlin };
/// How a contact's stiffness follows from its radii (engine.dem.stiffness and the law).
enum class StiffnessGeometry : std::uint8_t {
  Uniform,        ///< one stiffness per pair type (stiffness = "contact_time" or "constant"): the factor is 1
  LinearModulus,  ///< min(r_i, r_j)^2 / (r_i + r_j) for two particles, r for a wall (m): k_n = pi E* x factor
  Hertz,          ///< sqrt(R*), R* = r_i r_j / (r_i + r_j), a wall R* = r (m^(1/2)): K_n = 4/3 E* x factor
};

/// Force law of one pair type. A contact of radii r_i, r_j (a wall: r_i) has the normal stiffness
/// k_n = kn_coeff g and the tangential k_t = kt_coeff g with g = pair_geometry(r_i, r_j) (wall_geometry(r_i));
/// under Hertz-Mindlin both are multiplied by sqrt(delta) at overlap delta and the damping coefficient
/// c_n = damping(m*, k_n) by delta^(1/4).
struct ContactLaw {
  DemForceLaw force_law = DemForceLaw::Linear;
  StiffnessGeometry geometry = StiffnessGeometry::Uniform;
  double kn_coeff = 0;        ///< normal stiffness before the geometry factor. N/m (Uniform), N/m^2 (LinearModulus), N/m^2 (Hertz: N/m^1.5 with it)
  double kt_coeff = 0;        ///< tangential stiffness before the geometry factor, in kn_coeff's unit
  double damping_factor = 0;  ///< c_n = damping_factor sqrt(m* k_n): 2 gamma (linear), alpha (Hertz-Mindlin). 1
  double gamma = 0;           ///< linear: damping ratio of the normal and tangential dashpots (Hertz-Mindlin: 0). 1
  double ct_over_cn = 0;      ///< c_t / c_n: sqrt(2/7 k_t / k_n) (linear), sqrt(k_t / (1.5 k_n)) (Hertz-Mindlin). 1
  double friction = 0;        ///< Coulomb coefficient. 1
  double rolling_m = 0;       ///< rolling resistance lever arm. m
  double restitution = 0;     ///< restitution the law gives (the scene's, at least kDemMinRestitution). 1
  double duration_scaled = 0;  ///< omega0 t_c (linear) or the scaled duration of HertzResponse. 1
  double peak_scaled = 0;      ///< omega0 delta_max / v (linear) or HertzResponse::peak. 1
  double effective_modulus_Pa = 0;  ///< E* of the pair's materials (stiffness = "modulus"; else 0). Pa
  double ref_mass_kg = 0;      ///< effective mass m*_ref of a contact of mean-mass partners. kg
  double ref_kn = 0;           ///< k_n (Hertz-Mindlin: K_n) of that contact. N/m (N/m^1.5)

  /// The geometry factor of a contact of two particles of radii ri, rj (m), and of a particle of radius r
  /// with a wall. Both engines' paths compute a contact's stiffness through these, so that they agree bit for bit.
  double pair_geometry(double ri, double rj) const {
    switch (geometry) {
      case StiffnessGeometry::LinearModulus: {
        const double rm = ri < rj ? ri : rj;
        return rm * rm / (ri + rj);
      }
      case StiffnessGeometry::Hertz:
        return std::sqrt(ri * rj / (ri + rj));
      case StiffnessGeometry::Uniform:
        break;
    }
    return 1.0;
  }
  double wall_geometry(double r) const {
    switch (geometry) {
      case StiffnessGeometry::LinearModulus:
        return r;
      case StiffnessGeometry::Hertz:
        return std::sqrt(r);
      case StiffnessGeometry::Uniform:
        break;
    }
    return 1.0;
  }
  /// Normal damping coefficient of a contact of effective mass m (m* for a pair, m for a wall) and normal
  /// stiffness kn (kn_coeff x geometry): damping_factor sqrt(m kn). N s/m (Hertz-Mindlin: times delta^(1/4))
  double damping(double m_kg, double kn) const { return damping_factor * std::sqrt(m_kg * kn); }
  /// Duration (force > 0) of a contact of effective mass m and stiffness kn met at normal speed v (the
  /// linear law's does not depend on v). s
  double duration_s(double m_kg, double kn, double v_m_s) const;
  /// Deepest overlap of that contact. m
  double peak_overlap_m(double m_kg, double kn, double v_m_s) const;
};

/// The laws of every pair type of a run and the time-step facts derived from them.
struct ContactTable {
  std::array<ContactLaw, kPairTypeCount> law{};
  double impact_speed_m_s = 0;                  ///< the fastest impact the scene can produce: the shell speed plus a fall across the mill, head on with the shell speed. m/s
  double shortest_duration_s = 0;               ///< shortest contact of any pair the charge can form, at impact_speed_m_s. s
  PairType shortest_pair = PairType::BallBall;  ///< pair type of that contact (its two lightest partners)
  double shortest_peak_overlap_rel = 0;         ///< that contact's deepest overlap at impact_speed_m_s / the smaller radius. 1
  std::string stiffness_rule;                   ///< how k_n was chosen
  const ContactLaw& operator[](PairType t) const { return law[static_cast<int>(t)]; }
};

/// Laws per pair type from the scene's engine.dem settings, materials and contact coefficients, and the
/// charge's particles (their smallest members set the shortest contact; their mean members the reference
/// contact of reports and of the LIGGGHTS export). Damping from each pair type's restitution with the
/// contact's own effective mass.
///   stiffness "modulus" (default): E* = 1 / ((1 - nu_a^2) / E_a + (1 - nu_b^2) / E_b) of the two materials
///     ([materials.ball], [materials.coal], [materials.liner] for the shell, lifters and end walls);
///     linear: k_n = pi E* min(r_i, r_j)^2 / (r_i + r_j), a wall pi E* r (the PFC "deformability" form
///     k_n = A E* / L with A = pi min(r)^2, L = r_i + r_j); k_t = tangential_ratio k_n;
///     Hertz-Mindlin: K_n = 4/3 E* sqrt(R*), K_t = 8 G* sqrt(R*) with 1 / G* = (2 - nu_a) / G_a + (2 - nu_b) / G_b.
///   stiffness "contact_time": k_n = m*_ref (omega0 t_c)^2 / contact_time_s^2 per pair type, m*_ref from the
///     species' mean masses (ball-ball m_b/2, ball-coal m_b m_c/(m_b + m_c), coal-coal m_c/2, particle-wall the
///     particle's mean mass), so that a contact of mean-mass partners of any pair type lasts contact_time_s.
///   stiffness "constant": k_n = stiffness_N_m for every contact.
ContactTable make_contact_table(const Scene& scene, const Charge& charge);

/// Relative kinematics of one contact, i against j (or against a wall).
struct ContactKinematics {
  Eigen::Vector3d n;       ///< unit normal from j (or the wall) towards i
  double overlap_m = 0;    ///< > 0. m
  Eigen::Vector3d v_half;  ///< velocity of i's contact point relative to j's, half-step velocities (spring increment). m/s
  Eigen::Vector3d v_pred;  ///< the same at the predicted end-of-step velocities (dashpots). m/s
  Eigen::Vector3d w_pred;  ///< omega_i - omega_j at the predicted end-of-step velocities. rad/s
};

/// What a contact exerts on i (j gets the opposite force and rolling torque).
struct ContactForce {
  Eigen::Vector3d force;       ///< normal + tangential force on i. N
  Eigen::Vector3d tangential;  ///< tangential (friction) part. N
  Eigen::Vector3d rolling;     ///< rolling-resistance torque on i. N m
  double normal = 0;           ///< normal force (>= 0). N
  // contact_force<true> only:
  Eigen::Vector3d dissipative;  ///< dissipative part of `force` (see the head of this file). N
  double spring_release_J = 0;  ///< tangential spring energy let go in a Coulomb step (0 when sticking). J
};

/// Evaluates one contact and advances its tangential spring `xi` (m, in the tangent plane).
/// kn, kt, cn: the contact's normal and tangential stiffness (N/m) and normal damping coefficient (N s/m),
/// as ContactLaw gives them (under Hertz-Mindlin before the sqrt(delta) and delta^(1/4) factors, which this
/// applies); inertia_eff: I_i I_j / (I_i + I_j) or I_i for a wall (kg m^2); dt: time step (s); spring_dt: time
/// the spring advances (dt, or 0 on an initial evaluation; s); fresh: the contact was not touching at the
/// previous evaluation.
///
/// A fresh contact began tau = overlap / approach speed before the end of the step. The leapfrog applies
/// this evaluation's force over [t - dt/2, t + dt/2], so its dashpots are weighted by 1/2 + tau/dt and
/// its spring starts at v_t tau: the touch phase within a step then leaves no first-order error.
/// kDissipation: also out.dissipative and out.spring_release_J (see the head of this file); the forces are the
/// same bit for bit.
template <bool kDissipation = false>
[[gnu::always_inline]] inline void contact_force(const ContactLaw& law, double kn, double kt, double cn, double inertia_eff, double dt,
                                                 double spring_dt, bool fresh, const ContactKinematics& k, Eigen::Vector3d& xi,
                                                 ContactForce& out) {
  const Eigen::Vector3d& n = k.n;
  // Hertz-Mindlin: the stiffnesses at this overlap, K sqrt(delta), and the dashpot's delta^(1/4).
  if (law.force_law == DemForceLaw::HertzMindlin) {
    const double g = std::sqrt(k.overlap_m);
    kn *= g;
    kt *= g;
    cn *= std::sqrt(g);
  }
  // Weight of the dashpots and age of the spring on the first step of a contact.
  double w = 1.0, tau = spring_dt;
  if (fresh && spring_dt > 0) {
    const double approach = -k.v_half.dot(n);
    tau = approach * dt > k.overlap_m ? k.overlap_m / approach : dt;
    w = 0.5 + tau / dt;
  }
  // Normal: spring and dashpot, no attraction.
  const double vn = k.v_pred.dot(n);
  const double fn = std::max(0.0, kn * k.overlap_m - w * cn * vn);
  out.normal = fn;

  // Tangential spring: rotate into the current tangent plane (keeping its length), then advance.
  const Eigen::Vector3d ut_half = k.v_half - k.v_half.dot(n) * n;
  double spring_energy_before = 0;  // J
  if constexpr (kDissipation) spring_energy_before = fresh ? 0.0 : 0.5 * kt * xi.squaredNorm();
  if (fresh) {
    xi = ut_half * tau;
  } else {
    const double len2 = xi.squaredNorm();
    if (len2 > 0) {
      xi -= xi.dot(n) * n;
      const double new2 = xi.squaredNorm();
      if (new2 > 0) xi *= std::sqrt(len2 / new2);
    }
    xi += ut_half * spring_dt;
  }
  // Tangential force: spring and dashpot, capped by Coulomb friction (the spring reset to the cap).
  const Eigen::Vector3d ut_pred = k.v_pred - vn * n;
  Eigen::Vector3d ft = -kt * xi - (w * law.ct_over_cn * cn) * ut_pred;
  const double cap = law.friction * fn;
  const double ft2 = ft.squaredNorm();
  const bool capped = ft2 > cap * cap;
  if (capped) {
    ft *= ft2 > 0 ? cap / std::sqrt(ft2) : 0.0;
    if (kt > 0)
      xi = -ft / kt;
    else
      xi.setZero();
  }
  out.tangential = ft;
  out.force = fn * n + ft;

  // Rolling resistance against the relative rolling (the twist about n is left free).
  out.rolling.setZero();
  if (law.rolling_m > 0 && fn > 0) {
    const Eigen::Vector3d wr = k.w_pred - k.w_pred.dot(n) * n;
    const double wr_len = wr.norm();
    if (wr_len > 0) out.rolling = -std::min(law.rolling_m * fn / wr_len, inertia_eff / dt) * wr;
  }
  if constexpr (kDissipation) {
    out.dissipative = (fn - kn * k.overlap_m) * n;
    if (capped) {
      out.dissipative += ft;
      out.spring_release_J = spring_energy_before - 0.5 * kt * xi.squaredNorm();
    } else {
      out.dissipative -= (w * law.ct_over_cn * cn) * ut_pred;
      out.spring_release_J = 0;
    }
  }
}

}  // namespace millsim
