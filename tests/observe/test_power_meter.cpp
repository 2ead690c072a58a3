// The power meter and the simulated-time clock on hand-made frames: the drive power from the drum torque
// over the statistics window only, the torque balance (drum torque = gravity torque - dL/dt) with the
// charge's angular momentum in it, the quarter-revolution blocks behind the power's standard error; and
// SimClock's ticks (one output per tick, on the first frame at or after it).
#include <doctest/doctest.h>

#include <cmath>
#include <memory>

#include "engine/engine.h"
#include "observe/measurements.h"
#include "observe/power_meter.h"
#include "observe/sim_clock.h"
#include "observer_helpers.h"

using namespace millsim;

namespace {

constexpr double kMass = 2.0;   // kg
constexpr double kY = -0.5;     // the particle's y: on the lifting side. m
constexpr double kZ = -1.2;     // m
constexpr double kDt = 1e-3;    // s

/// One particle held at (0, kY, kZ) with velocity (0, 0, vz) at time t; the drum's torque is set by the test.
Frame frame_at(double t, double vz, double drum_torque_Nm, double omega) {
  static const auto props = [] {
    auto p = std::make_shared<ParticleProps>();
    p->radius_m = {0.03};
    p->mass_kg = {kMass};
    p->inertia_kg_m2 = {0.4 * kMass * 0.03 * 0.03};
    p->species = {Species::Ball};
    p->balls = 1;
    return p;
  }();
  Frame f;
  f.props = props;
  f.position_m = {{0, kY, kZ}};
  f.velocity_m_s = {{0, 0, vz}};
  f.omega_rad_s = {Eigen::Vector3d::Zero()};
  f.contacts = {0};
  f.ball_wall_contacts = {0};
  f.time_s = t;
  f.dt_s = kDt;
  f.drum_speed_rad_s = omega;
  f.drum_angle_rad = omega * t;
  f.drum_torque_Nm = drum_torque_Nm;
  return f;
}

/// Runs the meter from t = 0 to 5 s; torque_of(t, G, dLdt) gives the drum torque of each step.
template <class TorqueOf>
Measurements run_meter(const Scene& s, double accel_m_s2, TorqueOf torque_of) {
  const double w = s.mill.speed_rad_s;
  const double G = -s.run.gravity_m_s2 * kMass * kY;  // gravity torque about x. N m
  const double dLdt = kMass * kY * accel_m_s2;        // L_x = m (y vz - z vy) with vz = a t. N m
  PowerMeter p;
  return millsim::test::observe_frames(p, s, int(std::lround(5.0 / kDt)), [&](int i) {
    const double t = i * kDt;
    return i == 0 ? frame_at(0, 0, 0, w) : frame_at(t, accel_m_s2 * t, torque_of(t, G, dLdt), w);
  });
}

}  // namespace

TEST_SUITE("observers") {
  TEST_CASE("power meter: the mean drum torque of the statistics window, its power per metre and for the full mill, the balance exact") {
    Scene s = default_scene();
    s.run.startup_s = 1.0;
    s.run.duration_s = 5.0;
    const double w = s.mill.speed_rad_s, G = -s.run.gravity_m_s2 * kMass * kY;
    REQUIRE(G > 0);
    // Before the window the drum torque is five times larger: it must not enter the mean.
    const Measurements m = run_meter(s, 0.0, [](double t, double G_, double) { return t <= 1.0 ? 5 * G_ : G_; });
    CHECK(m.number("statistics_window_s") == doctest::Approx(4.0).epsilon(1e-9));
    CHECK(m.number("torque_Nm") == doctest::Approx(G).epsilon(1e-12));
    CHECK(m.number("power_W_per_m") == doctest::Approx(G * w / s.run.slice_length_m).epsilon(1e-12));
    CHECK(m.number("power_kW_full_mill") == doctest::Approx(G * w / s.run.slice_length_m * s.mill.length_m / 1000).epsilon(1e-12));
    CHECK(m.number("torque_balance_rel_error") < 1e-12);
    CHECK(m.number("torque_balance_max_interval_rel_error") < 1e-9);
    // Quarter-revolution blocks: 4 s of a 3.41 s turn hold 4 whole blocks, all of the same torque.
    const double block_s = 0.25 * 2 * M_PI / w;
    CHECK(m.count("power_blocks") == std::int64_t(std::floor(4.0 / block_s + 1e-9)));
    CHECK(m.number("power_W_per_m_stderr") == doctest::Approx(0.0));
    CHECK(m.number("revolutions") == doctest::Approx(4.0 * w / (2 * M_PI)).epsilon(1e-9));
  }

  TEST_CASE("power meter: the balance counts dL/dt with its sign, and reports a drum torque that ignores it") {
    Scene s = default_scene();
    s.run.startup_s = 1.0;
    s.run.duration_s = 5.0;
    const double a = 0.3;  // the particle's vz grows at 0.3 m/s^2. m/s^2
    const double G = -s.run.gravity_m_s2 * kMass * kY, dLdt = kMass * kY * a;
    // Torque on the drum = gravity torque - dL/dt: balanced.
    const Measurements ok = run_meter(s, a, [](double, double G_, double dLdt_) { return G_ - dLdt_; });
    CHECK(ok.number("torque_balance_rel_error") < 1e-9);
    CHECK(ok.number("torque_balance_max_interval_rel_error") < 1e-6);
    // A drum torque equal to the gravity torque alone misses dL/dt by |dL/dt| / |G|.
    const Measurements off = run_meter(s, a, [](double, double G_, double) { return G_; });
    CHECK(off.number("torque_balance_rel_error") == doctest::Approx(std::abs(dLdt) / G).epsilon(1e-6));
    // And with the sign of dL/dt reversed the error is twice that.
    const Measurements wrong = run_meter(s, a, [](double, double G_, double dLdt_) { return G_ + dLdt_; });
    CHECK(wrong.number("torque_balance_rel_error") == doctest::Approx(2 * std::abs(dLdt) / G).epsilon(1e-6));
  }

  TEST_CASE("sim clock: one tick per interval on the first frame at or after it, whatever the frames' spacing") {
    SimClock c(0.5, 0.5);
    CHECK_FALSE(c.tick(0.4999));
    CHECK(c.tick(0.5 - 1e-13));  // within 1e-12 s of the tick
    CHECK_FALSE(c.tick(0.5));    // never twice for one tick
    CHECK(c.next_s() == doctest::Approx(1.0));
    // A frame past several ticks gives one output, and the next tick moves past it by whole intervals.
    CHECK(c.tick(2.3));
    CHECK(c.next_s() == doctest::Approx(2.5));
    CHECK_FALSE(c.due(2.49));
    CHECK(c.due(2.5));
    // Frames of 1/3000 s from 0 to 10 s, a tick every 0.01 s: 1001 outputs (the ticks at 0 and at 10 s included).
    SimClock d = SimClock::multiples(0.0, 0.01);
    int n = 0;
    for (int i = 0; i <= 30000; ++i) n += d.tick(i / 3000.0);
    CHECK(n == 1001);
    // multiples() starts at the first multiple at or after t0.
    CHECK(SimClock::multiples(0.123, 0.05).next_s() == doctest::Approx(0.15));
    CHECK(SimClock::multiples(0.15, 0.05).next_s() == doctest::Approx(0.15));
  }
}
