// The outermost-ball tracker and the charge profile on synthetic frames with known answers, and the
// single-ball detachment test.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>

#include "charge/charge.h"
#include "engine/engine.h"
#include "engine_helpers.h"
#include "observe/charge_profile.h"
#include "observe/flight_tracker.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "scene/shell_angle.h"
#include "theory/theory.h"

using namespace millsim;
using namespace millsim::test;

namespace {

/// A frame of one ball at x with velocity v, touching the shell or nothing.
Frame synthetic_frame(std::shared_ptr<const ParticleProps> props, double t, const Eigen::Vector3d& x, const Eigen::Vector3d& v, bool on_shell,
                      bool touching) {
  Frame f;
  f.props = props;
  f.time_s = t;
  f.position_m = {x};
  f.velocity_m_s = {v};
  f.omega_rad_s = {Eigen::Vector3d::Zero()};
  f.contacts = {std::uint16_t(touching ? 1 : 0)};
  if (on_shell) {
    WallContact w;
    w.particle = 0;
    w.wall = WallKind::Shell;
    w.point_m = x * (1.75 / x.norm());
    f.wall_contacts.push_back(w);
  }
  return f;
}

/// One steel ball of r = 25 mm, 0.5 kg (a solid sphere's inertia; the tracker does not use it).
std::shared_ptr<ParticleProps> one_ball_props() {
  auto props = std::make_shared<ParticleProps>();
  props->radius_m = {0.025};
  props->mass_kg = {0.5};
  props->inertia_kg_m2 = {0.4 * 0.5 * 0.025 * 0.025};
  props->species = {Species::Ball};
  props->balls = 1;
  return props;
}

}  // namespace

TEST_SUITE("tracker") {
  TEST_CASE("a ball riding the shell, then a parabola from a known G, then a landing: G, D, B, theta_B") {
    auto props = one_ball_props();
    const double R = 1.75, Rc = R - 0.025, w = 1.8399, g = 9.81, dt = 1e-3;
    FlightTrackerSettings s;
    s.shell_radius_m = R;
    s.gravity_m_s2 = g;
    FlightTracker tr(s);
    // Ride the shell (contact with it) from theta = 60 deg to the detachment angle 127 deg.
    const double th_G = 127.0 * M_PI / 180;
    double t = 0;
    for (double th = 60 * M_PI / 180; th < th_G; th += w * dt) {
      const Eigen::Vector3d x(0, -Rc * std::sin(th), -Rc * std::cos(th));
      const Eigen::Vector3d v(0, -w * Rc * std::cos(th), w * Rc * std::sin(th));
      tr.observe(synthetic_frame(props, t, x, v, true, true));
      t += dt;
    }
    // Free flight from G with the shell velocity there.
    const Eigen::Vector3d G(0, -Rc * std::sin(th_G), -Rc * std::cos(th_G));
    const Eigen::Vector3d vG(0, -w * Rc * std::cos(th_G), w * Rc * std::sin(th_G));
    const double t_G = t;
    const double z_land = -0.65;
    int k = 0;
    Eigen::Vector3d last_x = G, last_v = vG;
    for (;; ++k) {
      const double tau = k * dt;
      const Eigen::Vector3d x = G + vG * tau + Eigen::Vector3d(0, 0, -0.5 * g * tau * tau);
      const Eigen::Vector3d v = vG + Eigen::Vector3d(0, 0, -g * tau);
      if (x.z() < z_land) break;
      tr.observe(synthetic_frame(props, t_G + tau, x, v, false, false));
      last_x = x;
      last_v = v;
    }
    // Landing on the charge: a contact with other particles, the bounce slows the fall.
    tr.observe(synthetic_frame(props, t_G + k * dt, last_x + last_v * dt, Eigen::Vector3d(0, 0.3 * last_v.y(), -0.2 * last_v.z()), false, true));

    REQUIRE(tr.flights().size() == 1);
    const Flight& fl = tr.flights()[0];
    CHECK((fl.detach_m - G).norm() < 1e-12);
    CHECK((fl.detach_v_m_s - vG).norm() < 1e-12);
    CHECK(fl.detach_theta_deg == doctest::Approx(127.0));
    CHECK((fl.D_m - last_x).norm() < 1e-12);  // the last free frame: |v_z| peaks there
    const Eigen::Vector2d B_exp = R * Eigen::Vector2d(last_x.y(), last_x.z()).normalized();
    CHECK((fl.B_m - B_exp).norm() < 1e-12);
    CHECK(fl.theta_B_deg == doctest::Approx(shell_theta_deg(B_exp.x(), B_exp.y())));
    CHECK(fl.theta_B_deg > 270.0);
    CHECK(fl.flight_time_s == doctest::Approx((k - 1) * dt));
    CHECK(fl.impact_speed_m_s == doctest::Approx(last_v.norm()));
    CHECK_FALSE(fl.first_contact_wall);
    CHECK(fl.lands_below_axis);
    const double apex = G.z() + vG.z() * vG.z() / (2 * g);
    CHECK(fl.apex_z_m == doctest::Approx(apex).epsilon(1e-4));
    CHECK(fl.drop_height_m == doctest::Approx(apex - last_x.z()).epsilon(1e-4));
  }

  TEST_CASE("a flight that meets a ball of the stream above the axis is a flight that does not land below it") {
    auto props = one_ball_props();
    FlightTrackerSettings s;
    s.shell_radius_m = 1.75;
    FlightTracker tr(s);
    // Leaves the shell at theta = 140 deg (z = 1.32 m), flies 0.3 s (rising, then falling a little), and
    // meets another flying ball at z ~ 1.3 m: D is above the axis.
    const Eigen::Vector3d G(0, -1.725 * std::sin(140 * M_PI / 180), -1.725 * std::cos(140 * M_PI / 180));
    const Eigen::Vector3d vG(0, 2.0, 1.5);
    tr.observe(synthetic_frame(props, 0, G, vG, true, true));
    for (int i = 1; i <= 300; ++i) {
      const double tau = i * 1e-3;
      tr.observe(synthetic_frame(props, tau, G + vG * tau + Eigen::Vector3d(0, 0, -4.905 * tau * tau), vG + Eigen::Vector3d(0, 0, -9.81 * tau), false,
                                 i == 300));
    }
    REQUIRE(tr.flights().size() == 1);
    CHECK(tr.flights()[0].D_m.z() > 1.0);
    CHECK_FALSE(tr.flights()[0].lands_below_axis);
  }

  TEST_CASE("short hops and balls not from the outermost layer are not flights") {
    auto props = one_ball_props();
    FlightTrackerSettings s;
    s.shell_radius_m = 1.75;
    FlightTracker tr(s);
    // An inner ball (far from the shell) leaves its neighbours for 0.5 s: not an outermost ball.
    const Eigen::Vector3d inner(0, -0.5, -0.8);
    tr.observe(synthetic_frame(props, 0, inner, Eigen::Vector3d::Zero(), false, true));
    for (int i = 1; i < 500; ++i) tr.observe(synthetic_frame(props, i * 1e-3, inner, Eigen::Vector3d::Zero(), false, false));
    tr.observe(synthetic_frame(props, 0.5, inner, Eigen::Vector3d::Zero(), false, true));
    // An outer ball hops for 10 ms: rattle, not a flight (min 0.2 sqrt(R/g) = 84 ms).
    const Eigen::Vector3d outer(0, -1.0, -1.4);
    tr.observe(synthetic_frame(props, 1.0, outer, Eigen::Vector3d::Zero(), true, true));
    for (int i = 1; i < 10; ++i) tr.observe(synthetic_frame(props, 1.0 + i * 1e-3, outer, Eigen::Vector3d::Zero(), false, false));
    tr.observe(synthetic_frame(props, 1.01, outer, Eigen::Vector3d::Zero(), true, true));
    // An outer ball thrown upwards meets a particle 0.2 s later, still rising: no fall, no D.
    tr.observe(synthetic_frame(props, 2.0, outer, Eigen::Vector3d::Zero(), true, true));
    for (int i = 1; i < 200; ++i)
      tr.observe(
          synthetic_frame(props, 2.0 + i * 1e-3, outer + Eigen::Vector3d(0, 0, 0.003 * i), Eigen::Vector3d(0, 1, 3 - 9.81 * i * 1e-3), false, false));
    tr.observe(synthetic_frame(props, 2.2, outer + Eigen::Vector3d(0, 0, 0.6), Eigen::Vector3d(0, 0.5, 0.2), false, true));
    CHECK(tr.flights().empty());
    CHECK(tr.min_flight_s() == doctest::Approx(0.2 * std::sqrt(1.75 / 9.81)));
  }

  TEST_CASE("charge profile: toe and shoulder are the ends of the footprint round the peak") {
    ProfileResult r;
    for (int b = 0; b < 180; ++b) {
      const double th = (b + 0.5) * 2.0;
      r.theta_deg.push_back(th);
      // Charge against the shell from 300 deg through 0 to 140 deg.
      r.solid_fraction.push_back((th >= 300 || th < 140) ? 0.5 + 0.01 * std::cos(th * M_PI / 180) : 0.02);
    }
    analyse_profile(r);
    CHECK(r.has_footprint);
    CHECK(r.toe_deg == doctest::Approx(300.0));
    CHECK(r.shoulder_deg == doctest::Approx(140.0));
    // The whole shell covered: no footprint (centrifuging).
    ProfileResult full;
    full.solid_fraction.assign(180, 0.4);
    analyse_profile(full);
    CHECK_FALSE(full.has_footprint);
  }
}

TEST_CASE("shell_lifting_half is shell_theta_deg < 180 for every input, the boundary and non-finite values included" *
          doctest::test_suite("tracker")) {
  const auto agrees = [](double y, double z) { return shell_lifting_half(y, z) == (shell_theta_deg(y, z) < 180.0); };
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(-2, 2);
  std::uniform_int_distribution<int> e(-330, 10);
  int checked = 0, lifting = 0;
  for (int k = 0; k < 200000; ++k) {
    // Points anywhere, and points within a factor 1e-12 ... 1e-330 of the line through C and the top.
    const double z = u(g), y = k % 2 ? u(g) : u(g) * std::pow(10.0, e(g));
    CHECK_MESSAGE(agrees(y, z), "y = " << y << ", z = " << z);
    ++checked;
    lifting += shell_lifting_half(y, z);
  }
  CHECK(lifting > checked / 4);
  CHECK(lifting < 3 * checked / 4);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const double tiny = std::numeric_limits<double>::denorm_min();
  for (double y : {0.0, -0.0, tiny, -tiny, 1e-300, -1e-300, 1.0, -1.0, inf, -inf, nan})
    for (double z : {0.0, -0.0, tiny, -tiny, 1.0, -1.0, 1e300, -1e300, inf, -inf, nan}) CHECK_MESSAGE(agrees(y, z), "y = " << y << ", z = " << z);
}
