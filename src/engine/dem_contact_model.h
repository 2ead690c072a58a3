// DemContactModel: the force law of the spring-dashpot DEM engine and its parameterisation.
//
// Normal: a linear spring and dashpot, F_n = k_n delta - c_n v_n (v_n > 0 separating), with no attraction:
// F_n is clamped at 0, so a contact ends when the dashpot would pull, before the overlap is gone. The
// clamp changes restitution and duration against the textbook half-period formulas (e = 0.3 set with
// gamma = -ln e / sqrt(pi^2 + ln^2 e) would give e = 0.397 and a contact 23 % shorter), so the damping
// ratio and stiffness are solved for the clamped oscillator (Schwager & Poeschel 2007): with
// omega0 = sqrt(k_n / m*) and gamma = c_n / (2 sqrt(m* k_n)) < 1, the force ends at
//   omega0 t_c = (pi - 2 asin gamma) / sqrt(1 - gamma^2)     and the restitution is  e = exp(-gamma omega0 t_c);
// for gamma > 1 (e < exp(-2)), with roots r1,2 = -gamma +- sqrt(gamma^2 - 1):
//   omega0 t_c = ln(r2 / r1) / sqrt(gamma^2 - 1)             and  e = (r1 / r2) exp(r1 omega0 t_c).
// Both depend on gamma only, so c_n = 2 gamma sqrt(m* k_n) per contact gives every contact (any mass
// ratio) exactly the restitution e of its pair type, and a duration t_c sqrt(m* / m*_ref).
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
// velocity, limited to what stops that relative rolling within one step.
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

/// Force law of one pair type.
struct ContactLaw {
  double kn_N_m = 0;       ///< normal stiffness. N/m
  double kt_N_m = 0;       ///< tangential stiffness. N/m
  double gamma = 0;        ///< damping ratio of the normal and the tangential dashpot. 1
  double ct_over_cn = 0;   ///< c_t / c_n = sqrt(2/7 k_t / k_n). 1
  double friction = 0;     ///< Coulomb coefficient. 1
  double rolling_m = 0;    ///< rolling resistance lever arm. m
  double restitution = 0;  ///< restitution the law gives (the scene's, at least kDemMinRestitution). 1
  double omega0_tc = 0;    ///< omega0 times the contact duration. 1
  double ref_mass_kg = 0;  ///< effective mass m*_ref the stiffness was set for. kg
  /// Contact duration (force > 0) of a contact of effective mass m (m* for a pair, m for a wall). s
  double duration_s(double m_kg) const { return omega0_tc * std::sqrt(m_kg / kn_N_m); }
  /// Normal damping coefficient of a contact of effective mass m: 2 gamma sqrt(m k_n). N s/m
  double damping_N_s_m(double m_kg) const { return 2 * gamma * std::sqrt(m_kg * kn_N_m); }
};

/// The laws of every pair type of a run and the time-step facts derived from them.
struct ContactTable {
  std::array<ContactLaw, kPairTypeCount> law{};
  double shortest_duration_s = 0;               ///< shortest contact duration of any pair the charge can form. s
  PairType shortest_pair = PairType::BallBall;  ///< pair type of that contact
  std::string stiffness_rule;                   ///< how k_n was chosen
  const ContactLaw& operator[](PairType t) const { return law[static_cast<int>(t)]; }
};

/// Laws per pair type. k_n: with engine.dem.stiffness_N_m > 0, that value for every pair type; otherwise
/// k_n = m*_ref (omega0 t_c)^2 / contact_time_s^2 with m*_ref from the species' mean masses in the charge
/// (ball-ball m_b/2, ball-coal m_b m_c/(m_b + m_c), coal-coal m_c/2, particle-wall the particle's mean
/// mass), so that a contact of mean-mass partners of any pair type lasts contact_time_s.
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
/// cn: normal damping coefficient of the contact (N s/m); inertia_eff: I_i I_j / (I_i + I_j) or I_i for a
/// wall (kg m^2); dt: time step (s); spring_dt: time the spring advances (dt, or 0 on an initial
/// evaluation; s); fresh: the contact was not touching at the previous evaluation.
///
/// A fresh contact began tau = overlap / approach speed before the end of the step. The leapfrog applies
/// this evaluation's force over [t - dt/2, t + dt/2], so its dashpots are weighted by 1/2 + tau/dt and
/// its spring starts at v_t tau: the touch phase within a step then leaves no first-order error.
/// kDissipation: also out.dissipative and out.spring_release_J (see the head of this file); the forces are the
/// same bit for bit.
template <bool kDissipation = false>
[[gnu::always_inline]] inline void contact_force(const ContactLaw& law, double cn, double inertia_eff, double dt, double spring_dt, bool fresh,
                                                 const ContactKinematics& k, Eigen::Vector3d& xi, ContactForce& out) {
  const Eigen::Vector3d& n = k.n;
  // Weight of the dashpots and age of the spring on the first step of a contact.
  double w = 1.0, tau = spring_dt;
  if (fresh && spring_dt > 0) {
    const double approach = -k.v_half.dot(n);
    tau = approach * dt > k.overlap_m ? k.overlap_m / approach : dt;
    w = 0.5 + tau / dt;
  }
  // Normal: spring and dashpot, no attraction.
  const double vn = k.v_pred.dot(n);
  const double fn = std::max(0.0, law.kn_N_m * k.overlap_m - w * cn * vn);
  out.normal = fn;

  // Tangential spring: rotate into the current tangent plane (keeping its length), then advance.
  const Eigen::Vector3d ut_half = k.v_half - k.v_half.dot(n) * n;
  double spring_energy_before = 0;  // J
  if constexpr (kDissipation) spring_energy_before = fresh ? 0.0 : 0.5 * law.kt_N_m * xi.squaredNorm();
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
  Eigen::Vector3d ft = -law.kt_N_m * xi - (w * law.ct_over_cn * cn) * ut_pred;
  const double cap = law.friction * fn;
  const double ft2 = ft.squaredNorm();
  const bool capped = ft2 > cap * cap;
  if (capped) {
    ft *= ft2 > 0 ? cap / std::sqrt(ft2) : 0.0;
    if (law.kt_N_m > 0)
      xi = -ft / law.kt_N_m;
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
    out.dissipative = (fn - law.kn_N_m * k.overlap_m) * n;
    if (capped) {
      out.dissipative += ft;
      out.spring_release_J = spring_energy_before - 0.5 * law.kt_N_m * xi.squaredNorm();
    } else {
      out.dissipative -= (w * law.ct_over_cn * cn) * ut_pred;
      out.spring_release_J = 0;
    }
  }
}

}  // namespace millsim
