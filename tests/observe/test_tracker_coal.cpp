// The tracker with coal: which contacts hold a riding ball and which end a flight
// (FlightTrackerSettings::coal_holds, coal_ends_flight), and the outer-ball layer (a ball carried on coal
// layers, no ball outboard of it), on synthetic frames with known answers.
#include <doctest/doctest.h>

#include <cmath>

#include "observe/flight_tracker.h"

using namespace millsim;

namespace {

constexpr double kR = 1.75, kRadius = 0.025, kG = 9.81, kDt = 1e-3;

/// `n` steel balls of r = 25 mm, 0.5 kg.
std::shared_ptr<ParticleProps> balls_props(int n) {
  auto p = std::make_shared<ParticleProps>();
  for (int i = 0; i < n; ++i) {
    p->radius_m.push_back(kRadius);
    p->mass_kg.push_back(0.5);
    p->inertia_kg_m2.push_back(0.4 * 0.5 * kRadius * kRadius);
    p->species.push_back(Species::Ball);
  }
  p->balls = n;
  return p;
}

/// What ball 0 touches in a frame.
struct Touch {
  bool shell = false;  ///< the shell (a wall contact)
  bool ball = false;   ///< another ball
  bool coal = false;   ///< coal
};

/// A frame of ball 0 at x with velocity v and the contacts `c`; further balls (`others`) sit still, each
/// touching the shell.
Frame frame(std::shared_ptr<const ParticleProps> props, double t, const Eigen::Vector3d& x, const Eigen::Vector3d& v, Touch c,
            const std::vector<Eigen::Vector3d>& others = {}) {
  Frame f;
  f.props = props;
  f.time_s = t;
  f.position_m = {x};
  f.velocity_m_s = {v};
  const int bw = int(c.shell) + int(c.ball);
  f.contacts = {std::uint16_t(bw + int(c.coal))};
  f.ball_wall_contacts = {std::uint16_t(bw)};
  for (const auto& o : others) {
    f.position_m.push_back(o);
    f.velocity_m_s.push_back(Eigen::Vector3d::Zero());
    f.contacts.push_back(1);
    f.ball_wall_contacts.push_back(1);
  }
  f.omega_rad_s.assign(f.position_m.size(), Eigen::Vector3d::Zero());
  if (c.shell) {
    WallContact w;
    w.particle = 0;
    w.wall = WallKind::Shell;
    w.point_m = x * (kR / x.norm());
    f.wall_contacts.push_back(w);
  }
  return f;
}

Eigen::Vector3d on_circle(double rho, double th) { return {0, -rho * std::sin(th), -rho * std::cos(th)}; }
Eigen::Vector3d circle_velocity(double rho, double th, double w) { return {0, -w * rho * std::cos(th), w * rho * std::sin(th)}; }

/// Ball 0 rides at radius rho from theta = th0 to th1 (touching `ride`), then flies freely from there and
/// lands on a ball once its centre is below z_land. Returns the time of the landing frame.
double ride_fly_land(FlightTracker& tr, std::shared_ptr<const ParticleProps> props, double& t, double rho, double th0, double th1, Touch ride,
                     double z_land = -0.6, const std::vector<Eigen::Vector3d>& others = {}) {
  const double w = 1.8399;
  for (double th = th0; th < th1; th += w * kDt, t += kDt) tr.observe(frame(props, t, on_circle(rho, th), circle_velocity(rho, th, w), ride, others));
  const Eigen::Vector3d G = on_circle(rho, th1), vG = circle_velocity(rho, th1, w);
  for (int k = 0;; ++k, t += kDt) {
    const double tau = k * kDt;
    const Eigen::Vector3d x = G + vG * tau + Eigen::Vector3d(0, 0, -0.5 * kG * tau * tau);
    const Eigen::Vector3d v = vG + Eigen::Vector3d(0, 0, -kG * tau);
    if (x.z() < z_land) {
      tr.observe(frame(props, t, x, Eigen::Vector3d(0, 0.3 * v.y(), -0.2 * v.z()), Touch{false, true, false}, others));
      return t;
    }
    tr.observe(frame(props, t, x, v, Touch{}, others));
  }
}

}  // namespace

TEST_SUITE("tracker") {
  TEST_CASE("ball_outboard: further out by more than the inner ball's radius and within r_i + r_j of its ray") {
    const Eigen::Vector3d xi(0, 0, -1.0);
    CHECK(ball_outboard(xi, 0.025, {0, 0, -1.1}, 0.025));
    CHECK(ball_outboard(xi, 0.025, {0.04, 0, -1.1}, 0.025));    // 0.04 m along the axis: within 0.05
    CHECK(ball_outboard(xi, 0.025, {0, 0.045, -1.6}, 0.025));   // 0.045 m across the ray, far out
    CHECK_FALSE(ball_outboard(xi, 0.025, {0, 0.06, -1.1}, 0.025));  // 0.06 m across: beside it, not outboard
    CHECK_FALSE(ball_outboard(xi, 0.025, {0, 0, -1.02}, 0.025));    // less than r_i further out
    CHECK_FALSE(ball_outboard(xi, 0.025, {0, 0, 1.1}, 0.025));      // the other side of the axis
    CHECK_FALSE(ball_outboard(xi, 0.025, {0, 0, -0.9}, 0.025));     // inboard
    CHECK_FALSE(ball_outboard({0, 0, 0}, 0.025, {0, 0, -1.1}, 0.025));  // on the axis: no outward ray
  }

  TEST_CASE("a ball that leaves the shell onto coal has not detached until it touches nothing (coal_holds); coal ignored, it has") {
    // Ball 0 rides the shell to 100 deg, then rides a coal layer (2 cm further in, within one diameter of
    // the shell) to 127 deg touching only coal, then flies and lands.
    const double th0 = 60 * M_PI / 180, th1 = 100 * M_PI / 180, thG = 127 * M_PI / 180, rho = kR - kRadius;
    for (const bool coal_holds : {true, false}) {
      CAPTURE(coal_holds);
      auto props = balls_props(1);
      FlightTrackerSettings s;
      s.shell_radius_m = kR;
      s.coal_holds = coal_holds;
      FlightTracker tr(s);
      double t = 0;
      const double w = 1.8399;
      for (double th = th0; th < th1; th += w * kDt, t += kDt)
        tr.observe(frame(props, t, on_circle(rho, th), circle_velocity(rho, th, w), Touch{true, false, false}));
      const double t_coal = t;
      ride_fly_land(tr, props, t, rho - 0.02, th1, thG, Touch{false, false, true});
      REQUIRE(tr.flights().size() == 1);
      const Flight& fl = tr.flights()[0];
      if (coal_holds) {
        CHECK(fl.detach_theta_deg == doctest::Approx(127.0).epsilon(0.002));
      } else {
        CHECK(fl.t_detach_s == doctest::Approx(t_coal));  // the first coal-only frame
        CHECK(fl.detach_theta_deg == doctest::Approx(100.0).epsilon(0.002));
      }
      CHECK(fl.lands_below_axis);
    }
  }

  TEST_CASE("a coal sphere met in the air ends the flight only with coal_ends_flight") {
    const double th0 = 60 * M_PI / 180, thG = 127 * M_PI / 180, rho = kR - kRadius, w = 1.8399;
    for (const bool coal_ends : {false, true}) {
      CAPTURE(coal_ends);
      auto props = balls_props(1);
      FlightTrackerSettings s;
      s.shell_radius_m = kR;
      s.coal_ends_flight = coal_ends;
      FlightTracker tr(s);
      double t = 0;
      for (double th = th0; th < thG; th += w * kDt, t += kDt)
        tr.observe(frame(props, t, on_circle(rho, th), circle_velocity(rho, th, w), Touch{true, false, false}));
      const Eigen::Vector3d G = on_circle(rho, thG), vG = circle_velocity(rho, thG, w);
      // Free flight; at 0.5 s (falling, z ~ 0.6 m: above the axis) one frame touching a coal sphere; the
      // ball lands on a ball once below z = -0.6 m.
      Eigen::Vector3d at_coal;
      for (int k = 0;; ++k, t += kDt) {
        const double tau = k * kDt;
        const Eigen::Vector3d x = G + vG * tau + Eigen::Vector3d(0, 0, -0.5 * kG * tau * tau), v = vG + Eigen::Vector3d(0, 0, -kG * tau);
        if (x.z() < -0.6) {
          tr.observe(frame(props, t, x, Eigen::Vector3d(0, 0, 0.5), Touch{false, true, false}));
          break;
        }
        if (k == 500) at_coal = x;
        tr.observe(frame(props, t, x, v, Touch{false, false, k == 500}));
      }
      REQUIRE(at_coal.z() > 0.0);
      REQUIRE(tr.flights().size() == 1);
      const Flight& fl = tr.flights()[0];
      if (coal_ends) {
        CHECK((fl.D_m - at_coal).norm() < 1e-12);
        CHECK_FALSE(fl.lands_below_axis);
      } else {
        CHECK(fl.D_m.z() < -0.55);
        CHECK(fl.lands_below_axis);
      }
    }
  }

  TEST_CASE("a ball that falls into a coal bed and stops there without meeting a ball has landed") {
    auto props = balls_props(1);
    FlightTrackerSettings s;
    s.shell_radius_m = kR;
    FlightTracker tr(s);
    double t = 0;
    const double th0 = 60 * M_PI / 180, thG = 127 * M_PI / 180, rho = kR - kRadius, w = 1.8399;
    for (double th = th0; th < thG; th += w * kDt, t += kDt)
      tr.observe(frame(props, t, on_circle(rho, th), circle_velocity(rho, th, w), Touch{true, false, false}));
    const Eigen::Vector3d G = on_circle(rho, thG), vG = circle_velocity(rho, thG, w);
    Eigen::Vector3d last = Eigen::Vector3d::Zero();
    for (int k = 0;; ++k, t += kDt) {
      const double tau = k * kDt;
      const Eigen::Vector3d x = G + vG * tau + Eigen::Vector3d(0, 0, -0.5 * kG * tau * tau), v = vG + Eigen::Vector3d(0, 0, -kG * tau);
      if (x.z() < -0.6) break;
      tr.observe(frame(props, t, x, v, Touch{}));
      last = x;
    }
    // Into the coal: slowed over 20 frames touching only coal, then at rest in it.
    for (int k = 1; k <= 20; ++k, t += kDt) tr.observe(frame(props, t, last + Eigen::Vector3d(0, 0, -0.002 * k), Eigen::Vector3d(0, 0, -0.5 + 0.02 * k), Touch{false, false, true}));
    CHECK(tr.flights().empty());  // still falling (slowly) in the coal: not yet landed
    tr.observe(frame(props, t, last + Eigen::Vector3d(0, 0, -0.04), Eigen::Vector3d::Zero(), Touch{false, false, true}));
    REQUIRE(tr.flights().size() == 1);
    CHECK((tr.flights()[0].D_m - last).norm() < 1e-12);  // |v_z| peaked at the last free frame
  }

  TEST_CASE("the outer-ball layer tracks a ball carried on coal layers, the shell layer does not; a ball outboard of it covers it") {
    const double th0 = 60 * M_PI / 180, thG = 120 * M_PI / 180;
    const double rho = kR - kRadius - 0.15;  // on ~4 layers of 20 mm coal: beyond one diameter of the shell
    for (const TrackerLayer layer : {TrackerLayer::Shell, TrackerLayer::OuterBall}) {
      for (const bool covered : {false, true}) {
        CAPTURE(int(layer));
        CAPTURE(covered);
        // Ball 1 against the shell, outboard of ball 0 at its detachment angle (or far away along the axis).
        const Eigen::Vector3d other = on_circle(kR - kRadius, thG) + Eigen::Vector3d(covered ? 0.0 : 0.5, 0, 0);
        auto props = balls_props(2);
        FlightTrackerSettings s;
        s.shell_radius_m = kR;
        s.layer = layer;
        FlightTracker tr(s);
        double t = 0;
        ride_fly_land(tr, props, t, rho, th0, thG, Touch{false, false, true}, -0.6, {other});
        const bool expect = layer == TrackerLayer::OuterBall && !covered;
        CHECK(tr.flights().size() == (expect ? 1u : 0u));
        if (expect) CHECK(tr.flights()[0].detach_theta_deg == doctest::Approx(120.0).epsilon(0.002));
      }
    }
  }
}
