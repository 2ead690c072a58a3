// The health monitor's speed check on hand-made frames: balls against (1 + 2 e) x the physical bound, the
// particles that are not balls against the speed at which they would carry the heaviest particle's kinetic
// energy at the balls' limit.
#include <doctest/doctest.h>

#include <cmath>
#include <memory>

#include "engine/drum_geometry.h"
#include "engine/engine.h"
#include "observe/health_monitor.h"
#include "util/error.h"

using namespace millsim;

namespace {

/// A frame of one 60 mm ball and one 10 mm coal sphere in the paper mill, at rest near the bottom, not
/// touching; the speeds are set by the test.
Frame two_particles(double ball_speed, double coal_speed) {
  auto props = std::make_shared<ParticleProps>();
  props->radius_m = {0.03, 0.01};
  props->mass_kg = {4.0 / 3 * M_PI * 0.03 * 0.03 * 0.03 * 7800, 4.0 / 3 * M_PI * 0.01 * 0.01 * 0.01 * 1300};
  props->inertia_kg_m2 = {0.4 * props->mass_kg[0] * 0.03 * 0.03, 0.4 * props->mass_kg[1] * 0.01 * 0.01};
  props->species = {Species::Ball, Species::Coal};
  props->balls = 1;
  Frame f;
  f.props = props;
  f.position_m = {{0, -0.2, -1.6}, {0, 0.2, -1.6}};
  f.velocity_m_s = {{0, ball_speed, 0}, {0, 0, coal_speed}};
  f.omega_rad_s = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  f.contacts = {0, 0};
  f.ball_wall_contacts = {0, 0};
  return f;
}

}  // namespace

TEST_SUITE("health") {
  TEST_CASE("speed check: a ball above (1 + 2e) x the bound fails; a light coal sphere only above sqrt(m_heaviest / m) x that") {
    Scene s = default_scene();
    s.run.on_health = HealthAction::Warn;  // count, do not throw
    const DrumGeometry g = make_drum_geometry(s);
    const double vb = physical_speed_bound(s), limit = (1 + 2 * 0.3) * vb;  // e = 0.3 everywhere
    const Frame start = two_particles(0, 0);
    const double ratio = std::sqrt(start.props->mass_kg[0] / start.props->mass_kg[1]);  // 12.7
    REQUIRE(ratio > 12);
    struct Case {
      double ball, coal;
      bool fails;
      int particle;  // named in the message
    };
    const Case cases[] = {{0.99 * limit, 0.99 * limit, false, -1},
                          {1.01 * limit, 0, true, 0},                   // the ball
                          {0, 1.05 * limit, false, -1},                 // a coal sphere squeezed out (the DEM: 1.51-1.61 x vb)
                          {0, 0.99 * ratio * limit, false, -1},         // at the heaviest particle's energy
                          {0, 1.01 * ratio * limit, true, 1}};          // beyond it
    for (const Case& c : cases) {
      INFO("ball at " << c.ball / vb << " x the bound, coal at " << c.coal / vb);
      HealthMonitor h;
      const RunContext ctx{s, g, EngineInfo{}, "", nullptr};
      h.begin(ctx, start);
      const Frame f = two_particles(c.ball, c.coal);
      // (Two particles make a tiny energy budget, 1/2 M v_b^2: the energy check may fail too; only the speed
      // check is judged here.)
      h.observe(f);
      CHECK((h.counts()[HealthMonitor::Speed] == 1) == c.fails);
      if (c.fails) {
        INFO(h.first_failure());
        CHECK(h.first_failure().find(std::string("particle ") + std::to_string(c.particle) + " (" + (c.particle == 0 ? "ball" : "coal")) !=
              std::string::npos);
      }
    }
    // With run.on_health = "stop" the first failure throws, naming the check.
    s.run.on_health = HealthAction::Stop;
    HealthMonitor h;
    const RunContext ctx{s, g, EngineInfo{}, "", nullptr};
    h.begin(ctx, start);
    CHECK_THROWS_WITH_AS(h.observe(two_particles(1.01 * limit, 0)), doctest::Contains("check 'speed'"), RunError);
  }
}
