// The spring-dashpot DEM engine: the contact law against the analytic clamped oscillator (head-on, on a
// wall, oblique), free fall, energy conservation, grazing impacts, walls and neighbour list against brute
// force, torque balance, thread-count independence, the time-step refusal.
#include <doctest/doctest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <vector>

#include "engine/dem/dem_engine.h"
#include "engine/dem/dem_walls.h"
#include "engine/drum_geometry.h"
#include "engine/dem/neighbor_list.h"
#include "engine/team_tuner.h"
#include "engine_helpers.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"

using namespace millsim;
using namespace millsim::test;

namespace {

constexpr double kPi = std::numbers::pi;

/// The analytic no-attraction linear spring-dashpot (Schwager & Poeschel 2007), written independently of
/// the engine's form: beta = c / 2m*, omega_d = sqrt(k/m* - beta^2); the force k x + c x' reaches zero at
/// omega_d t = pi - atan2(2 beta omega_d, k/m* - 2 beta^2), and e = exp(-beta t) there.
struct Analytic {
  double duration_s, restitution;
};
Analytic clamped_oscillator(double k, double c, double m) {
  const double w0sq = k / m, beta = c / (2 * m), wd = std::sqrt(w0sq - beta * beta);
  const double t = (kPi - std::atan2(2 * beta * wd, w0sq - 2 * beta * beta)) / wd;
  return {t, std::exp(-beta * t)};
}

/// A collision measured on the frames: restitution, and the duration of the force from the touch
/// (interpolated on the gap, which is linear within a step) to the end of the force (the midpoint between
/// the last evaluation with a force and the first without: the last step whose end velocity changed
/// carried half of the last force).
struct Measured {
  double restitution = 0;
  double duration_s = 0;
  double overlap_duration_s = 0;  // touch until the gap opens again
};

template <class Gap, class Velocity>
Measured measure(Engine& e, Gap gap_of, Velocity vel_of, double v_in) {
  Measured out;
  const double dt = e.info().dt_s;
  double g_prev = gap_of(e.frame()), t_touch = 0, t_change = 0, t_open = 0;
  bool touched = false, opened = false;
  // Plain vectors for the comparison: a one-element Eigen::VectorXd copy made GCC 12 warn of a 16-byte
  // access to its 8-byte buffer (-Warray-bounds, a false positive of the packet copy).
  const auto values = [](const Eigen::VectorXd& q) { return std::vector<double>(q.data(), q.data() + q.size()); };
  std::vector<double> v_prev = values(vel_of(e.frame()));
  for (int n = 0; n < 2000000; ++n) {
    e.step();
    const Frame& f = e.frame();
    const double g = gap_of(f);
    if (!touched && g <= 0) t_touch = f.time_s - dt + dt * g_prev / (g_prev - g), touched = true;
    if (touched && !opened && g > 0) t_open = f.time_s - dt + dt * (-g_prev) / (g - g_prev), opened = true;
    const std::vector<double> v = values(vel_of(f));
    if (v != v_prev) t_change = f.time_s;
    v_prev = v;
    g_prev = g;
    if (opened && f.time_s > t_change + 5 * dt) break;
  }
  REQUIRE(opened);
  out.duration_s = t_change - 0.5 * dt - t_touch;
  out.overlap_duration_s = t_open - t_touch;
  out.restitution = v_prev[0] / v_in;
  return out;
}

/// Head-on collision of two balls along y at closing speed v (the helpers' set-up), measured as above.
Measured head_on(const Scene& s, double v, double ratio, double* k_out = nullptr, double* c_out = nullptr, double* m_out = nullptr) {
  const double r = 0.025, m1 = 0.5, m2 = m1 * ratio, gap = 0.0107;
  const double v1 = v * m2 / (m1 + m2), v2 = -v * m1 / (m1 + m2);
  Charge c = charge_of({ball({0, -r - gap, 0}, r, m1, {0, v1, 0}), ball({0, r + gap, 0}, r, m2, {0, v2, 0})});
  DemEngine e(s, c);
  const double m_eff = m1 * m2 / (m1 + m2);
  const ContactLaw& law = e.contact_table()[PairType::BallBall];
  const double k = law.kn_coeff * law.pair_geometry(r, r);
  if (k_out) *k_out = k;
  if (c_out) *c_out = law.damping(m_eff, k);
  if (m_out) *m_out = m_eff;
  return measure(
      e, [&](const Frame& f) { return (f.position_m[1] - f.position_m[0]).norm() - 2 * r; },
      [](const Frame& f) {
        Eigen::VectorXd q(1);
        q(0) = f.velocity_m_s[1].y() - f.velocity_m_s[0].y();
        return q;
      },
      v);
}

/// A ball falling at speed v onto the flat bottom stave, with tangential speed v_t along y (starting at
/// y0 on the stave).
DemEngine drop_engine(const Scene& s, double v, double v_t = 0, double gap = 0.0107, double y0 = 0, double r = 0.025, double m = 0.5) {
  return DemEngine(s, charge_of({ball({0, y0, -s.mill.radius_m + r + gap}, r, m, {0, v_t, -v})}));
}

/// Steps until particle p has touched something and touches nothing again.
void through_contact(Engine& e, int p = 0) {
  int n = 0;
  while (e.frame().contacts[p] == 0 && n < 5000000) e.step(), ++n;
  while (e.frame().contacts[p] > 0 && n < 5000000) e.step(), ++n;
  REQUIRE(n < 5000000);
}

Scene dem_collision_scene(double e, double mu = 0.0) {
  Scene s = collision_scene(EngineKind::Dem, e, mu);
  // Contact-level tests resolve a contact in ~20 steps (the mill default, 0.1, resolves it in 10: the head-on
  // test measures what that costs one contact; the convergence study shows the mill's observables hold).
  s.engine.dem.dt_fraction = 0.05;
  return s;
}

double kinetic(const Frame& f) {
  double k = 0;
  for (size_t i = 0; i < f.size(); ++i)
    k += 0.5 * f.props->mass_kg[i] * f.velocity_m_s[i].squaredNorm() + 0.5 * f.props->inertia_kg_m2[i] * f.omega_rad_s[i].squaredNorm();
  return k;
}

Scene lab_short_dem(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = {"engine.kind=dem"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return lab_short(sets);
}

}  // namespace

TEST_SUITE("dem") {
  TEST_CASE("clamped oscillator: damping ratio and duration give the set restitution; e = 0 runs as the floor") {
    for (double e : {1.0, 0.9, 0.6, 0.3, 0.2, exp(-2.0), 0.1, 0.03, kDemMinRestitution}) {
      const double g = damping_ratio_for_restitution(e);
      INFO("e = " << e << ", gamma = " << g);
      CHECK(clamped_restitution(g) == doctest::Approx(e).epsilon(1e-10));
      // The independent form of the same oscillator (underdamped side).
      if (g < 0.999 && g > 0) {
        const Analytic a = clamped_oscillator(1.0, 2 * g, 1.0);
        CHECK(a.restitution == doctest::Approx(e).epsilon(1e-10));
        CHECK(a.duration_s == doctest::Approx(clamped_duration_omega0(g)).epsilon(1e-10));
      }
    }
    // The textbook ratio -ln e / sqrt(pi^2 + ln^2 e) is for a dashpot that may pull: clamped it gives 0.397.
    const double naive = -std::log(0.3) / std::sqrt(kPi * kPi + std::log(0.3) * std::log(0.3));
    CHECK(clamped_restitution(naive) == doctest::Approx(0.397).epsilon(1e-3));
    CHECK(damping_ratio_for_restitution(0.0) == damping_ratio_for_restitution(kDemMinRestitution));
  }

  TEST_CASE("head-on: restitution within 1 % and duration within 2 % of the analytic values, mass ratio 1 and 100") {
    for (double e_set : {0.3, 0.6, 0.9}) {
      Scene s = dem_collision_scene(e_set);
      for (double ratio : {1.0, 100.0}) {
        // A fine step for the comparison (dt = t_c / 2000 of the mean-mass contact).
        s.engine.dt_s = 5e-7;
        double k = 0, c = 0, m = 0;
        const Measured fine = head_on(s, 1.0, ratio, &k, &c, &m);
        const Analytic a = clamped_oscillator(k, c, m);
        INFO("e_set = " << e_set << ", mass ratio " << ratio << ": e = " << fine.restitution << " (analytic " << a.restitution << "), duration "
                        << fine.duration_s << " s (analytic " << a.duration_s << " s)");
        CHECK(std::abs(fine.restitution / a.restitution - 1) < 0.01);
        CHECK(std::abs(fine.duration_s / a.duration_s - 1) < 0.02);
        // The calibration: the set restitution for any mass ratio; the stiffness of the modulus rule, pi E* r^2 / 2r
        // with E* = E / (2 (1 - nu^2)) for two balls of one material.
        CHECK(a.restitution == doctest::Approx(e_set).epsilon(1e-9));
        const MaterialSpec& steel = s.materials.ball;
        const double e_star = steel.youngs_modulus_Pa / (2 * (1 - steel.poisson_ratio * steel.poisson_ratio));
        CHECK(k == doctest::Approx(kPi * e_star * 0.025 / 2).epsilon(1e-12));
        // The contact-level step (dt_fraction 0.05 of the shortest contact, dem_collision_scene) stays within 1.5 %.
        s.engine.dt_s = 0;
        const Measured coarse = head_on(s, 1.0, ratio);
        INFO("automatic dt: e = " << coarse.restitution << ", duration " << coarse.duration_s << " s");
        MESSAGE("head-on e_set = " << e_set << ", mass ratio " << ratio << ": fine dt: e error " << fine.restitution / a.restitution - 1
                                   << ", duration error " << fine.duration_s / a.duration_s - 1 << "; automatic dt: e error "
                                   << coarse.restitution / e_set - 1 << ", duration error " << coarse.duration_s / a.duration_s - 1
                                   << " (overlap lasts " << fine.overlap_duration_s / a.duration_s << " x the force)");
        CHECK(std::abs(coarse.restitution / e_set - 1) < 0.015);
        CHECK(std::abs(coarse.duration_s / a.duration_s - 1) < 0.03);
        // The error against the step, for the mill's default step (docs/dem.md, "The default step").
        for (double f : {0.1, 0.15, 0.2, 0.3}) {
          Scene sf = s;
          sf.engine.dem.dt_fraction = f;
          const Measured m2 = head_on(sf, 1.0, ratio);
          if (f == Scene{}.engine.dem.dt_fraction) CHECK(std::abs(m2.restitution / e_set - 1) < 0.05);
          MESSAGE("head-on e_set = " << e_set << ", mass ratio " << ratio << ", dt_fraction " << f << ": e error " << m2.restitution / e_set - 1
                                     << ", duration error " << m2.duration_s / a.duration_s - 1);
        }
      }
    }
  }

  TEST_CASE("restitution does not depend on the speed or on when in a step the contact begins") {
    Scene s = dem_collision_scene(0.3);
    for (double v : {0.3, 1.0, 3.0, 7.0})
      for (double gap : {0.0107, 0.0123, 0.0151}) {
        const Collision c = two_ball_collision(s, v, 1.0, 0.025, 0.5, gap);
        const Collision w = wall_drop(s, v, 0.025, 0.5, gap);
        INFO("v = " << v << " m/s, gap " << gap << ": pair e = " << c.restitution << ", wall e = " << w.restitution);
        CHECK(std::abs(c.restitution - 0.3) < 0.005);
        CHECK(std::abs(w.restitution - 0.3) < 0.005);
      }
  }

  TEST_CASE("a ball on a wall: restitution within 1 %, duration within 2 % of the analytic values") {
    for (double e_set : {0.3, 0.6, 0.9}) {
      Scene s = dem_collision_scene(e_set);
      s.engine.dt_s = 5e-7;
      const double R = s.mill.radius_m, r = 0.025, v = 1.0;
      DemEngine e = drop_engine(s, v);
      const ContactLaw& law = e.contact_table()[PairType::BallWall];
      const double k = law.kn_coeff * law.wall_geometry(r);
      const Analytic a = clamped_oscillator(k, law.damping(0.5, k), 0.5);
      const Measured m = measure(
          e, [&](const Frame& f) { return f.position_m[0].z() - (-R + r); },
          [](const Frame& f) {
            Eigen::VectorXd q(1);
            q(0) = f.velocity_m_s[0].z();
            return q;
          },
          v);
      INFO("e_set = " << e_set << ": e = " << m.restitution << ", duration " << m.duration_s << " s (analytic " << a.duration_s << ")");
      MESSAGE("wall e_set = " << e_set << ": e error " << m.restitution / a.restitution - 1 << ", duration error "
                              << m.duration_s / a.duration_s - 1);
      CHECK(std::abs(m.restitution / a.restitution - 1) < 0.01);
      CHECK(std::abs(m.duration_s / a.duration_s - 1) < 0.02);
      CHECK(a.restitution == doctest::Approx(e_set).epsilon(1e-9));
      // A ball on a wall of the same material: k_n = pi E* r, twice a pair's of equal balls (pi E* r / 2).
      const double e_star = s.materials.ball.youngs_modulus_Pa / (2 * (1 - 0.3 * 0.3));
      CHECK(k == doctest::Approx(kPi * e_star * r).epsilon(1e-12));
    }
    // e = 0 runs as e = 0.01: the ball stays down.
    Scene s0 = dem_collision_scene(0.0);
    const Collision w = wall_drop(s0, 3.0);
    CHECK(w.restitution == doctest::Approx(kDemMinRestitution).epsilon(0.05));
  }

  TEST_CASE("free fall: exact to round-off (velocity Verlet is exact for a constant force)") {
    Scene s = collision_scene(EngineKind::Dem, 0.3, 0.5, 9.81);
    s.engine.dt_s = 5e-5;
    DemEngine e(s, charge_of({ball({0, 0, 0.3}, 0.02, 0.3, {0.1, 0.2, 0.5})}));
    for (int i = 0; i < 4000; ++i) e.step();
    const double t = 4000 * 5e-5;
    const Frame& f = e.frame();
    CHECK(f.velocity_m_s[0].z() == doctest::Approx(0.5 - 9.81 * t).epsilon(1e-12));
    CHECK(f.position_m[0].z() == doctest::Approx(0.3 + 0.5 * t - 0.5 * 9.81 * t * t).epsilon(1e-12));
    CHECK(f.position_m[0].y() == doctest::Approx(0.2 * t).epsilon(1e-12));
    CHECK(f.contacts[0] == 0);
  }

  TEST_CASE("e = 1, mu = 0: a drum of ~290 balls bouncing under gravity conserves energy over 1 s, both laws") {
    // Velocity Verlet conserves energy to O(dt^2) per contact; the bound is checked at the automatic step
    // (dt = 0.05 t_c) and at half of it, where the error must have fallen at least twofold. Hertz-Mindlin's
    // elastic energy is 2/5 K_n delta^(5/2) (DemEngine::elastic_energy_J).
    for (const std::string law : {"linear", "hertz_mindlin"}) {
    INFO("contact law " << law);
    double drift_at[2] = {0, 0};
    const char* fractions[2] = {"0.05", "0.025"};
    for (int k = 0; k < 2; ++k) {
      Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {"engine.kind=dem", "run.settle_s=2", "engine.dem.contact_law=" + law,
                                                                     std::string("engine.dem.dt_fraction=") + fractions[k]});
      for (auto& p : s.contact.pairs) p = PairCoefficients{0.0, 1.0, 0.0};
      const Charge c = build_charge(s);
      DemEngine e(s, c);
      const double g = s.run.gravity_m_s2;
      auto total = [&]() {
        const Frame& f = e.frame();
        double pot = 0;
        for (size_t i = 0; i < f.size(); ++i) pot += f.props->mass_kg[i] * g * f.position_m[i].z();
        return kinetic(f) + pot + e.elastic_energy_J();
      };
      const double E0 = total();
      double drift = 0, k_max = 0;
      while (e.frame().time_s < -1.0) {
        e.step();
        drift = std::max(drift, std::abs(total() - E0));
        k_max = std::max(k_max, kinetic(e.frame()));
      }
      INFO("dt_fraction " << fractions[k] << ": max |E - E0| = " << drift << " J, peak kinetic energy " << k_max << " J");
      MESSAGE(law << ": energy at dt_fraction " << std::string(fractions[k]) << ": max |E - E0| = " << drift << " J against a peak kinetic energy of " << k_max
                  << " J (" << c.particles.size() << " balls)");
      CHECK(drift < (k == 0 ? 2e-3 : 1e-3) * k_max);
      CHECK(k_max > 1.0);  // the charge did fall and bounce
      drift_at[k] = drift;
    }
    CHECK(drift_at[1] < 0.5 * drift_at[0]);
    }
  }

  TEST_CASE("oblique impacts on a wall: sticking reverses the contact-point slip to -e; gross sliding gives J_t = mu J_n") {
    const double v = 0.5, r = 0.025, m = 0.5, I = 0.4 * m * r * r;
    // Sticking: (2/7) tan(psi) < mu. Spin and the translational tangential velocity follow from J_t = 2/7 m (1 + e) u0.
    for (double e_set : {0.3, 0.7}) {
      Scene s = dem_collision_scene(e_set, 1.0);
      s.engine.dem.contact_time_s = 2e-4;  // small overlaps: levers within 0.2 % of r
      s.engine.dt_s = 1e-7;
      for (double psi_deg : {5.0, 20.0, 35.0, 50.0}) {
        const double psi = psi_deg * kPi / 180, vn = v * std::cos(psi), u0 = v * std::sin(psi);
        DemEngine e = drop_engine(s, vn, u0, 0.001);
        through_contact(e);
        const Frame& f = e.frame();
        const double vy = f.velocity_m_s[0].y(), wx = f.omega_rad_s[0].x();
        const double u = vy + r * wx;  // contact point (0, 0, -r): v + omega x a
        const double jt = 2.0 / 7 * m * (1 + e_set) * u0;
        INFO("e = " << e_set << ", psi = " << psi_deg << " deg: u/u0 = " << u / u0 << ", v_y " << vy << " (analytic " << u0 - jt / m << "), omega_x "
                    << wx << " (analytic " << -jt * r / I << ")");
        CHECK(u / u0 == doctest::Approx(-e_set).epsilon(0.01));
        CHECK(vy == doctest::Approx(u0 - jt / m).epsilon(0.01));
        CHECK(wx == doctest::Approx(-jt * r / I).epsilon(0.01));
        CHECK(f.velocity_m_s[0].z() / vn == doctest::Approx(e_set).epsilon(0.01));
      }
    }
    // Gross sliding: tan(psi) > 7/2 mu (1 + e); the slip never stops.
    Scene s = dem_collision_scene(0.3, 0.3);
    s.engine.dem.contact_time_s = 2e-4;
    s.engine.dt_s = 1e-7;
    for (double psi_deg : {60.0, 70.0, 80.0}) {
      const double psi = psi_deg * kPi / 180, vn = v * std::cos(psi), u0 = v * std::sin(psi);
      DemEngine e = drop_engine(s, vn, u0, 0.001);
      through_contact(e);
      const Frame& f = e.frame();
      const double jn = m * (1 + 0.3) * vn, jt = 0.3 * jn;
      INFO("psi = " << psi_deg << " deg: v_y " << f.velocity_m_s[0].y() << " (analytic " << u0 - jt / m << ")");
      CHECK(f.velocity_m_s[0].y() == doctest::Approx(u0 - jt / m).epsilon(0.005));
      CHECK(f.omega_rad_s[0].x() == doctest::Approx(-jt * r / I).epsilon(0.01));
    }
  }

  TEST_CASE("oblique sticking impact of two balls: contact-point slip reversed to -e, J_t = 2/7 m* (1 + e) u0, equal spins") {
    const double v = 0.5, r = 0.025, m = 0.5, I = 0.4 * m * r * r, e_set = 0.5;
    Scene s = dem_collision_scene(e_set, 1.0);
    s.engine.dem.contact_time_s = 2e-4;
    s.engine.dt_s = 1e-7;
    for (double psi_deg : {10.0, 30.0, 50.0}) {
      const double psi = psi_deg * kPi / 180;
      // Ball 0 moves along +y with impact parameter 2r sin(psi) below ball 1 (at rest at the centre).
      DemEngine e(s, charge_of({ball({0, -2 * r * std::cos(psi) - 0.002, -2 * r * std::sin(psi)}, r, m, {0, v, 0}), ball({0, 0, 0}, r, m)}));
      through_contact(e);
      const Frame& f = e.frame();
      const Eigen::Vector3d n(0, -std::cos(psi), -std::sin(psi));  // from ball 1 to ball 0 at the touch
      const Eigen::Vector3d t(0, std::sin(psi), -std::cos(psi));   // tangent along the incoming slip of ball 0
      const double u0 = v * std::sin(psi);
      const double jt = 2.0 / 7 * (m / 2) * (1 + e_set) * u0;
      const Eigen::Vector3d dv0 = f.velocity_m_s[0] - Eigen::Vector3d(0, v, 0);
      const Eigen::Vector3d rel = f.velocity_m_s[0] - f.velocity_m_s[1] - r * (f.omega_rad_s[0] + f.omega_rad_s[1]).cross(n);
      INFO("psi = " << psi_deg << ": u/u0 = " << rel.dot(t) / u0 << ", dv_t " << dv0.dot(t) << " (analytic " << -jt / m << ")");
      CHECK(rel.dot(t) / u0 == doctest::Approx(-e_set).epsilon(0.02));
      CHECK(dv0.dot(t) == doctest::Approx(-jt / m).epsilon(0.02));
      CHECK((f.omega_rad_s[0] - f.omega_rad_s[1]).norm() < 1e-9 * f.omega_rad_s[0].norm());
      CHECK(f.omega_rad_s[0].norm() == doctest::Approx(jt * r / I).epsilon(0.02));
      CHECK((m * (f.velocity_m_s[0] + f.velocity_m_s[1]) - Eigen::Vector3d(0, m * v, 0)).norm() < 1e-12);
    }
  }

  TEST_CASE("grazing frictional impacts on a wall gain no energy at any incidence 0-89 deg") {
    // Friction must not add energy: the energy of the tangential motion and spin after the contact stays
    // below the incoming tangential energy (sticking with e = 1 conserves it exactly), and the total below
    // the incoming one. Both at the automatic step and at a 10x finer one.
    const double r = 0.025, m = 0.5, I = 0.4 * m * r * r;
    for (double e_set : {0.3, 1.0})
      for (double mu : {0.2, 0.5})
        for (double dt_scale : {1.0, 0.1}) {
          // A large drum, so that the bottom stave is long enough for a grazing contact (0.36 m).
          Scene s = dem_collision_scene(e_set, mu);
          s.mill.radius_m = 2.0;
          s.engine.dt_s = dt_scale * DemEngine::max_stable_dt(s, charge_of({ball({0, 0, 0}, r, m)}));
          double worst_total = 0, worst_tangential = 0;
          int worst_total_deg = -1, worst_tangential_deg = -1;
          for (int deg = 0; deg <= 89; ++deg) {
            const double psi = deg * kPi / 180, v = 2.0, u0 = v * std::sin(psi);
            DemEngine e = drop_engine(s, v * std::cos(psi), u0, 0.0005, -0.1, r, m);
            const double k0 = kinetic(e.frame());
            through_contact(e);
            const Frame& f = e.frame();
            REQUIRE(std::abs(f.position_m[0].y()) < 0.17);
            const double total = kinetic(f) / k0;
            if (total > worst_total) worst_total = total, worst_total_deg = deg;
            if (deg == 0) continue;
            const double et = 0.5 * m * (f.velocity_m_s[0].y() * f.velocity_m_s[0].y() + f.velocity_m_s[0].x() * f.velocity_m_s[0].x()) +
                              0.5 * I * f.omega_rad_s[0].squaredNorm();
            const double tangential = et / (0.5 * m * u0 * u0);
            if (tangential > worst_tangential) worst_tangential = tangential, worst_tangential_deg = deg;
          }
          INFO("e = " << e_set << ", mu = " << mu << ", dt x " << dt_scale << ": largest energy ratio after/before " << worst_total << " at "
                      << worst_total_deg << " deg; largest tangential + spin energy ratio " << worst_tangential << " at " << worst_tangential_deg
                      << " deg");
          const double tol = dt_scale == 1.0 ? 1e-3 : 1e-5;
          CHECK(worst_total <= 1.0 + tol);
          CHECK(worst_tangential <= 1.0 + tol);
          MESSAGE("e = " << e_set << ", mu = " << mu << ", dt x " << dt_scale << ": max E_after/E_before " << worst_total << " (at "
                         << worst_total_deg << " deg), max tangential " << worst_tangential << " (at " << worst_tangential_deg << " deg)");
        }
  }

  TEST_CASE("walls: sphere-box contacts agree with DrumGeometry's box poses at any drum angle") {
    Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {});
    const DrumGeometry g = make_drum_geometry(s);
    DemWalls walls(g, 0.02);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    int hits = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      const double phi = 3 * u(rng);
      walls.set_angle(phi);
      const double a = kPi * u(rng), rho = g.radius_m - 0.035 + 0.04 * u(rng);
      const Eigen::Vector3d x(0.05 * u(rng), -rho * std::sin(a), -rho * std::cos(a));
      const double r = 0.012;
      std::vector<int> near;
      walls.near(x, r, [&](int w) { near.push_back(w); });
      for (size_t b = 0; b < g.staves.size() + g.lifters.size(); ++b) {
        const DrumBox& box = b < g.staves.size() ? g.staves[b] : g.lifters[b - g.staves.size()];
        // Brute force in the box frame of DrumGeometry.
        const Eigen::Matrix3d R = DrumGeometry::box_rotation(box, phi);
        const Eigen::Vector3d q = R.transpose() * (x - DrumGeometry::box_center(box, phi));
        const Eigen::Vector3d h(box.half_axial_m, box.half_tangential_m, box.half_radial_m);
        const Eigen::Vector3d cp = q.cwiseMax(-h).cwiseMin(h);
        const double d = (q - cp).norm();
        WallHit hit;
        const bool touch = walls.touch(int(b), x, r, hit);
        CHECK(touch == (d < r));
        const bool listed = std::find(near.begin(), near.end(), int(b)) != near.end();
        if (d < r) CHECK(listed);
        if (touch && d > 0) {
          ++hits;
          const Eigen::Vector3d p = DrumGeometry::box_center(box, phi) + R * cp;
          CHECK((hit.point - p).norm() < 1e-12);
          CHECK((hit.normal - (x - p).normalized()).norm() < 1e-9);
          CHECK(hit.overlap_m == doctest::Approx(r - d).epsilon(1e-9));
        }
      }
    }
    CHECK(hits > 100);
  }

  TEST_CASE("wall list: each particle's row is the walls near it, in order, its owner each entry's, any thread count") {
    Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {});
    const DrumGeometry g = make_drum_geometry(s);
    const double skin = 0.004;
    DemWalls walls(g, 0.012 + skin);
    walls.set_angle(0.7);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Eigen::Vector3d> x;
    std::vector<double> r;
    for (int i = 0; i < 800; ++i) {
      const double a = kPi * u(rng), rho = (g.radius_m - 0.02) * std::sqrt(0.5 + 0.5 * u(rng));
      x.emplace_back(g.half_length_m * u(rng), -rho * std::sin(a), -rho * std::cos(a));
      r.push_back(i % 2 ? 0.012 : 0.006);
    }
    for (int threads : {1, 2}) {
      WallList list;
      list.build(walls, x, r, skin, nullptr, threads);
      int entries = 0, misowned = 0, wrong = 0;
      for (int i = 0; i < int(x.size()); ++i) {
        std::vector<int> near;
        walls.near(x[size_t(i)], r[size_t(i)] + skin, [&](int w) { near.push_back(w); });
        std::vector<int> row;
        for (std::int32_t k = list.row_begin(i); k < list.row_end(i); ++k) {
          row.push_back(list.wall(k));
          misowned += list.owners()[k] != i;
        }
        wrong += row != near;
        entries += int(row.size());
      }
      INFO("threads " << threads);
      CHECK(entries > 200);  // particles near the shell and the end walls
      CHECK(size_t(entries) == list.size());
      CHECK(misowned == 0);
      CHECK(wrong == 0);
    }
  }

  TEST_CASE("neighbour list: every pair within r_i + r_j + skin exactly once, any thread count, across rebuilds") {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<Eigen::Vector3d> x;
    std::vector<double> r;
    for (int i = 0; i < 1500; ++i) {
      x.emplace_back(0.2 * u(rng) - 0.1, 0.6 * u(rng) - 0.3, 0.6 * u(rng) - 0.3);
      r.push_back(i % 3 == 0 ? 0.02 + 0.01 * u(rng) : 0.005);  // a wide mixture: multi-cell search
    }
    const double skin = 0.004;
    for (int threads : {1, 2}) {
      NeighborList nl(r, skin, Eigen::Vector3d(-0.1, -0.3, -0.3), Eigen::Vector3d(0.1, 0.3, 0.3));
      nl.build(x, threads);
      std::set<std::pair<int, int>> listed;
      for (int i = 0; i < int(x.size()); ++i)
        for (int k = nl.row_begin(i); k < nl.row_end(i); ++k) listed.insert({std::min(i, nl.partner(k)), std::max(i, nl.partner(k))});
      size_t expected = 0;
      for (int i = 0; i < int(x.size()); ++i)
        for (int j = i + 1; j < int(x.size()); ++j)
          if ((x[i] - x[j]).norm() < r[i] + r[j] + skin) {
            ++expected;
            CHECK(listed.count({i, j}) == 1);
          }
      CHECK(listed.size() == expected);
      CHECK(nl.size() == expected);
      // Each entry's owner is the particle whose row holds it (the DEM's owner pass reads it entry by entry).
      int misowned = 0;
      for (int i = 0; i < int(x.size()); ++i)
        for (int k = nl.row_begin(i); k < nl.row_end(i); ++k) misowned += nl.owners()[k] != i;
      CHECK(misowned == 0);
      // Incidence rows list each entry under its partner.
      size_t inc = 0;
      for (int j = 0; j < int(x.size()); ++j)
        for (int m = nl.incident_begin(j); m < nl.incident_end(j); ++m) {
          CHECK(nl.partner(nl.incident(m)) == j);
          ++inc;
        }
      CHECK(inc == expected);
      // A rebuild after small moves maps entries of the same pair to each other.
      const std::vector<int> old_partner(nl.partners(), nl.partners() + nl.size());
      std::vector<int> old_owner(nl.size());
      for (int i = 0; i < int(x.size()); ++i)
        for (int k = nl.row_begin(i); k < nl.row_end(i); ++k) old_owner[k] = i;
      auto y = x;
      for (auto& p : y) p += Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.001;
      nl.build(y, threads);
      int mapped = 0;
      for (int i = 0; i < int(y.size()); ++i)
        for (int k = nl.row_begin(i); k < nl.row_end(i); ++k) {
          const int p = nl.previous_entry()[k];
          if (p < 0) continue;
          ++mapped;
          CHECK(old_owner[p] == i);
          CHECK(old_partner[p] == nl.partner(k));
        }
      CHECK(mapped > 0.8 * expected);
      for (int i = 0; i < int(y.size()); ++i)
        for (int k = nl.row_begin(i); k < nl.row_end(i); ++k) misowned += nl.owners()[k] != i;
      CHECK(misowned == 0);
    }
  }

  TEST_CASE("neighbour list: renumbered particles keep their pairs' owners, and the entry map follows them") {
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<Eigen::Vector3d> x;
    std::vector<double> r;
    for (int i = 0; i < 1200; ++i) {
      x.emplace_back(0.2 * u(rng) - 0.1, 0.5 * u(rng) - 0.25, 0.5 * u(rng) - 0.25);
      r.push_back(i % 4 == 0 ? 0.02 : 0.012);  // equal radii within each size: owners by key
    }
    const Eigen::Vector3d lo(-0.1, -0.25, -0.25), hi(0.1, 0.25, 0.25);
    std::vector<std::int32_t> key(x.size());
    for (size_t i = 0; i < x.size(); ++i) key[i] = std::int32_t(i);
    NeighborList nl(r, 0.004, lo, hi);
    nl.build(x, key, nullptr, 2);
    // Pairs by key: (owner key, partner key).
    auto pairs_of = [](const NeighborList& l, const std::vector<std::int32_t>& k) {
      std::vector<std::pair<int, int>> p;
      for (int i = 0; i < int(k.size()); ++i)
        for (int e = l.row_begin(i); e < l.row_end(i); ++e) p.push_back({k[size_t(i)], k[size_t(l.partner(e))]});
      return p;
    };
    const auto before = pairs_of(nl, key);
    // Renumber in cell order, move a little, build again.
    const std::vector<std::int32_t> order = nl.cell_order(x);
    CHECK(order != key);
    std::vector<Eigen::Vector3d> y(x.size());
    std::vector<std::int32_t> key2(x.size());
    std::vector<double> r2(x.size());
    for (size_t i = 0; i < x.size(); ++i) {
      y[i] = x[size_t(order[i])] + Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.0005;
      key2[i] = key[size_t(order[i])];
      r2[i] = r[size_t(order[i])];
    }
    nl.renumber(order);
    nl.build(y, key2, &order, 1);
    // Rows are sorted by key, and a mapped entry is the same pair (same owner, same partner) as before.
    int mapped = 0;
    for (int i = 0; i < int(y.size()); ++i)
      for (int e = nl.row_begin(i); e < nl.row_end(i); ++e) {
        if (e + 1 < nl.row_end(i)) CHECK(key2[size_t(nl.partner(e))] < key2[size_t(nl.partner(e + 1))]);
        const int j = nl.partner(e);
        CHECK((r2[size_t(j)] < r2[size_t(i)] || (r2[size_t(j)] == r2[size_t(i)] && key2[size_t(j)] > key2[size_t(i)])));
        const int p = nl.previous_entry()[size_t(e)];
        if (p < 0) continue;
        ++mapped;
        CHECK(before[size_t(p)] == std::make_pair(int(key2[size_t(i)]), int(key2[size_t(j)])));
      }
    CHECK(mapped > 0.9 * before.size());
    // The same pairs as a fresh list of the moved particles in the charge's numbering finds.
    std::vector<Eigen::Vector3d> y_by_key(x.size());
    for (size_t i = 0; i < x.size(); ++i) y_by_key[size_t(key2[i])] = y[i];
    NeighborList fresh(r, 0.004, lo, hi);
    fresh.build(y_by_key, key, nullptr, 1);
    auto a = pairs_of(nl, key2), b = pairs_of(fresh, key);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    CHECK(a == b);
  }

  TEST_CASE("refusal: engine.dt_s above the stable limit is an InputError naming engine.dt_s and the allowed value") {
    Scene s = lab_short_dem();
    const Charge c = build_charge(s);
    const double limit = DemEngine::max_stable_dt(s, c);
    std::ostringstream o;
    o.precision(6);
    o << limit;
    s.engine.dt_s = 1.5 * limit;
    try {
      DemEngine e(s, c);
      FAIL("no InputError");
    } catch (const InputError& err) {
      const std::string msg = err.what();
      INFO(msg);
      CHECK(msg.find("engine.dt_s") != std::string::npos);
      CHECK(msg.find(o.str()) != std::string::npos);
    }
    // Allowed with allow_unstable_dt, and at the limit itself.
    s.engine.dem.allow_unstable_dt = true;
    CHECK_NOTHROW(DemEngine(s, c));
    s.engine.dem.allow_unstable_dt = false;
    s.engine.dt_s = limit;
    DemEngine ok(s, c);
    CHECK(ok.info().dt_s == limit);
    // Automatic: dt_fraction x the shortest contact duration.
    s.engine.dt_s = 0;
    DemEngine autodt(s, c);
    CHECK(autodt.info().dt_s == limit);
    CHECK(autodt.info().dt_rule.find("auto") == 0);
  }

  TEST_CASE("a resting bed stays still: the lab mill settled with the drum at rest") {
    const Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {"engine.kind=dem", "run.settle_s=1.2"});
    DemEngine e(s, build_charge(s));
    while (e.frame().time_s < -0.3) e.step();
    const auto p0 = e.frame().position_m;
    double max_overlap = 0;
    while (e.frame().time_s + e.info().dt_s < 0) {
      e.step();
      max_overlap = std::max(max_overlap, e.frame().max_overlap_rel);
    }
    double disp = 0, speed = 0;
    for (size_t i = 0; i < p0.size(); ++i) {
      disp += (e.frame().position_m[i] - p0[i]).norm();
      speed += e.frame().velocity_m_s[i].norm();
    }
    disp /= p0.size();
    speed /= p0.size();
    INFO("mean creep " << disp << " m, mean speed " << speed << " m/s, max overlap " << max_overlap);
    MESSAGE("resting bed: mean creep " << disp << " m, mean speed " << speed << " m/s, max overlap " << max_overlap);
    CHECK(disp < 1e-3);
    CHECK(speed < 0.01);
    CHECK(max_overlap < 0.05);
  }
}

TEST_CASE("torque balance: drum torque = gravity torque - dL/dt on the lab mill (DEM)" * doctest::test_suite("dem")) {
  RunOptions o;
  const RunOutcome r = run_scene(lab_short_dem(), o);
  const auto& j = r.summary;
  INFO(j.to_json().dump(1));
  CHECK_FALSE(r.failed);
  CHECK(j.text("engine") == "dem");
  MESSAGE("DEM lab mill: torque balance error " << j.number("torque_balance_rel_error") << " (largest interval "
                                                << j.number("torque_balance_max_interval_rel_error") << "), power " << j.number("power_W_per_m")
                                                << " W/m, max overlap " << j.number("max_overlap_rel"));
  CHECK(j.number("torque_balance_rel_error") < 0.01);
  CHECK(j.number("torque_balance_max_interval_rel_error") < 0.05);
  CHECK(j.number("com_y_m") < -0.01);
  CHECK(j.number("power_W_per_m") > 0);
  CHECK(j.count("escaped") == 0);
}

TEST_CASE("thread-count independence: threads = 1 and 2 give the same final state, bit for bit" * doctest::test_suite("dem")) {
  RunOptions o;
  const std::vector<std::string> sets = {"run.duration_s=0.3", "run.startup_s=0.1", "run.spinup_s=0.1"};
  auto with = [&](const char* t) {
    auto v = sets;
    v.push_back(t);
    return lab_short_dem(v);
  };
  const RunOutcome a = run_scene(with("engine.dem.threads=1"), o);
  const RunOutcome b = run_scene(with("engine.dem.threads=2"), o);
  CHECK(a.summary.count("threads") == 1);
  CHECK(b.summary.count("threads") == 2);
  CHECK(a.state_hash == b.state_hash);
  CHECK(a.summary.number("power_W_per_m") == b.summary.number("power_W_per_m"));
  const RunOutcome c = run_scene(with("engine.dem.threads=2"), o);
  CHECK(c.state_hash == b.state_hash);
  // The default policy may switch the team between steps (TeamTuner); all threads on every step is the same.
  Scene fixed = with("engine.dem.threads=2");
  fixed.engine.dem.thread_policy = ThreadPolicy::Fixed;
  CHECK(run_scene(fixed, o).state_hash == b.state_hash);
}

TEST_CASE("golden state hash of a small scene, each contact law (Box2D-style determinism check)" * doctest::test_suite("dem")) {
  // The committed hashes pin the whole DEM pipeline (scene defaults, charge builder, stiffness and damping
  // rules, contact law, integration, neighbour lists) for either law. The state is the same for any thread
  // count (the test above) and for the scalar and the vector contact kernel (test_dem_kernel.cpp). A
  // deliberate change to any of them updates the files:
  //   MILLSIM_UPDATE_GOLDEN=1 ./build/tests/millsim_tests -ts=dem -tc="golden*"
  RunOptions o;
  for (const char* law : {"linear", "hertz_mindlin"}) {
    CAPTURE(law);
    const Scene s = lab_short_dem({"run.duration_s=0.3", "run.startup_s=0.1", "run.spinup_s=0.1", std::string("engine.dem.contact_law=") + law});
    const RunOutcome r = run_scene(s, o);
    REQUIRE_FALSE(r.failed);
    const std::string path = std::string(MILLSIM_SCENES_DIR) + "/../tests/golden/lab_short_dem_" + law + ".txt";
    if (std::getenv("MILLSIM_UPDATE_GOLDEN")) std::ofstream(path) << r.state_hash << "\n";
    std::ifstream f(path);
    std::string golden;
    f >> golden;
    INFO("golden file " << path << " (regenerate with MILLSIM_UPDATE_GOLDEN=1 after a deliberate change)");
    CHECK(!golden.empty());
    CHECK(r.state_hash == golden);
  }
}

TEST_CASE("the thread tuner picks the faster team, ends a probe at a stalled step and probes again when the load changes" *
          doctest::test_suite("dem")) {
  const int probe = 2 * TeamTuner::kProbeRounds * TeamTuner::kProbeSteps;
  // Idle machine: two threads take 0.6 of one thread's time.
  TeamTuner idle(2, true);
  for (int k = 0; k < probe; ++k) idle.record_step(idle.team() == 2 ? 0.6e-3 : 1e-3);
  CHECK(idle.team() == 2);
  // A busy core: a step on two threads waits ~ a time slice at a barrier; the probe stops at the first one.
  TeamTuner busy(2, true);
  int steps = 0;
  int full_steps = 0;
  while (busy.probes() == 1 && busy.team() == 1 && steps < probe) busy.record_step(1e-3), ++steps;
  while (busy.team() == 2 && full_steps < probe) busy.record_step(20e-3), ++full_steps;
  CHECK(steps == TeamTuner::kProbeSteps);
  CHECK(full_steps == 3);  // two warm-up steps (a waking thread may take ~1 ms), then the first counted one
  CHECK(busy.team() == 1);
  // The idle tuner on two threads sees its steps slow down 3x: within a watch window it probes again, and
  // with the competing process it now picks one thread.
  const long before = idle.probes();
  for (int k = 0; k < TeamTuner::kWatchSteps; ++k) idle.record_step(1.8e-3);
  CHECK(idle.probes() == before + 1);
  for (int k = 0; k < probe && idle.probes() == before + 1; ++k) idle.record_step(idle.team() == 2 ? 20e-3 : 1e-3);
  CHECK(idle.team() == 1);
  // Fixed: always all threads, never a probe.
  TeamTuner fixed(2, false);
  for (int k = 0; k < 100; ++k) fixed.record_step(1.0);
  CHECK(fixed.team() == 2);
  CHECK(fixed.probes() == 0);
}

TEST_CASE("a single ball riding a no-slip liner detaches where cos(alpha) = omega^2 R_c / g (DEM)" * doctest::test_suite("dem")) {
  // The theory's premise, isolated: one ball carried by the shell without slip or rolling (mu = 100 and a
  // rolling lever of 1 m lock it to the liner) leaves the shell when gravity's normal component equals the
  // centripetal force, at alpha from the upward vertical with cos(alpha) = omega^2 R_c / g, R_c = R - r
  // the radius of its centre; theta_G = 180 - alpha from the bottom point C in the rotation direction.
  // A 360-stave shell stands for the cylinder (its inner faces lie within R (1 - cos 0.5 deg) = 10 um of it). The
  // ball touches two or three facets at once: each contact's rolling torque stops its share of the ball's
  // inertia in a step (DemEngine::Impl::rolling_inertia); when each stopped all of it, the 1 m lever's lock
  // overshot and gained energy on landing at most steps (stopped by the speed or energy check), so the
  // detachment is checked at three steps.
  for (const char* fraction : {"0.05", "0.03", "0.02"}) {
    const Scene s = load_scene(
        MILLSIM_SCENES_DIR "/lab/lab_mill.toml",
        {"engine.kind=dem", "mill.liner.lifters=0", "mill.shell_staves=360", "charge.ball_diameter_min_m=0.03", "charge.ball_diameter_max_m=0.03",
         "charge.ball_load_kg=0.6", "contact.ball_wall.friction=100", "contact.ball_wall.rolling_friction_m=1.0", "contact.ball_wall.restitution=0.1",
         "contact.ball_end.friction=0", "run.settle_s=0.3", "run.startup_s=0.6", "run.duration_s=4.0",
         // The locking contact (a 1 m rolling lever on a 15 mm ball) is contact-level stiff: fine steps.
         std::string("engine.dem.dt_fraction=") + fraction});
    millsim::test::check_single_ball_detachment(s, 0.015, 2.0, std::string("DEM single ball, dt_fraction ") + fraction);
  }
}

TEST_CASE("the phase clock: every step's wall time is in one of its parts, list builds in rebuild only" * doctest::test_suite("dem")) {
  for (const char* threads : {"engine.dem.threads=1", "engine.dem.threads=2"}) {
    const Scene s = lab_short_dem({threads, "engine.dem.thread_policy=\"fixed\""});
    DemEngine e(s, build_charge(s));
    CHECK(e.phase_times().steps == 0);
    CHECK(e.phase_times().total_s() == 0);
    const long builds0 = e.list_builds();
    // Steps without a list build add nothing to rebuild. 400 steps at least, and on until the settling bed
    // has moved far enough for a build.
    bool quiet_step_seen = false;
    int steps = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (; steps < 400 || (e.list_builds() == builds0 && steps < 20000); ++steps) {
      const long b = e.list_builds();
      const DemPhaseTimes before = e.phase_times();
      e.step();
      if (e.list_builds() == b) {
        CHECK(e.phase_times().rebuild_s == before.rebuild_s);
        quiet_step_seen = true;
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const DemPhaseTimes& p = e.phase_times();
    INFO(threads << ": drift " << p.drift_s << " rebuild " << p.rebuild_s << " owner " << p.owner_s << " partner " << p.partner_s << " gather "
                 << p.gather_s << " serial " << p.serial_s << " of " << wall << " s");
    CHECK(quiet_step_seen);
    CHECK(p.steps == steps);
    CHECK(e.list_builds() > builds0);
    CHECK(p.rebuild_s > 0);
    for (double part : {p.drift_s, p.owner_s, p.partner_s, p.gather_s, p.serial_s}) CHECK(part > 0);
    // The parts are disjoint stretches of the steps: together no more than the loop, and most of it.
    CHECK(p.total_s() <= wall);
    CHECK(p.total_s() > 0.5 * wall);
  }
}

TEST_CASE("morton_cell_ranks: a permutation of the cells along the Z-order curve, each octant of 2 x 2 x 2 cells together") {
  const int nx = 5, ny = 4, nz = 3;
  const std::vector<std::int32_t> rank = morton_cell_ranks(nx, ny, nz);
  REQUIRE(rank.size() == size_t(nx * ny * nz));
  std::vector<int> seen(rank.size(), 0);
  for (std::int32_t r : rank) {
    REQUIRE(r >= 0);
    REQUIRE(r < std::int32_t(rank.size()));
    ++seen[size_t(r)];
  }
  for (int s : seen) CHECK(s == 1);
  auto cell = [&](int x, int y, int z) { return rank[size_t((z * ny + y) * nx + x)]; };
  // The first 2 x 2 x 2 block takes the first eight places, x fastest, then y, then z.
  CHECK(cell(0, 0, 0) == 0);
  CHECK(cell(1, 0, 0) == 1);
  CHECK(cell(0, 1, 0) == 2);
  CHECK(cell(1, 1, 0) == 3);
  CHECK(cell(0, 0, 1) == 4);
  CHECK(cell(1, 1, 1) == 7);
  // Along the curve, a cell's neighbour one layer up is nearer than a whole layer away (row order: nx ny = 20).
  CHECK(std::abs(cell(2, 2, 1) - cell(2, 2, 0)) < nx * ny);
}
