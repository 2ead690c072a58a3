// Bullet at every time step: the isolated experiments behind the drum's convergence (docs/bullet.md,
// "Bullet at any time step"). A ball carried by the turning liner, the theory's detachment point, a ball
// carried by a lifter face, and the step ladder 1/250 ... 1/10 000 s.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "charge/charge.h"
#include "engine/engine.h"
#include "engine_helpers.h"
#include "run/runner.h"
#include "scene/scene_loader.h"

using namespace millsim;

namespace {

constexpr double kPi = std::numbers::pi;

std::string dt_set(double dt) { return "engine.dt_s=" + std::to_string(dt); }

/// One 30 mm ball in the laboratory drum (R = 0.25 m, 75 % of critical) on a bare 72-stave shell, locked
/// to the liner by friction 100 and a rolling-resistance lever of 1 m, as the DEM's detachment test.
Scene single_ball(double dt, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = {"mill.liner.lifters=0",
                                   "mill.shell_staves=72",
                                   "charge.ball_diameter_min_m=0.03",
                                   "charge.ball_diameter_max_m=0.03",
                                   "charge.ball_load_kg=0.6",
                                   "contact.ball_wall.friction=100",
                                   "contact.ball_wall.rolling_friction_m=1.0",
                                   "contact.ball_wall.restitution=0.1",
                                   "contact.ball_end.friction=0",
                                   "run.settle_s=0.3",
                                   "run.startup_s=0.6",
                                   "run.duration_s=4.0",
                                   "engine.kind=bullet",
                                   dt_set(dt)};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", sets);
}

/// Mean |v_t - omega r| of a ball riding the shell between theta = 30 and 100 deg (from C in the rotation
/// direction), after the drum reached its speed. m/s
struct Ride {
  int riding_steps = 0;
  double mean_slip_m_s = 0;
};
Ride ride(const Scene& s) {
  const Charge c = build_charge(s);
  auto e = make_engine(s, c);
  const double w = s.mill.speed_rad_s, Rc = s.mill.radius_m - c.particles[0].radius_m;
  Ride out;
  double slip = 0;
  while (e->frame().time_s < 2.0) {
    e->step();
    const Frame& f = e->frame();
    if (f.time_s < s.run.spinup_s + 0.05) continue;
    const Eigen::Vector3d p = f.position_m[0];
    const double r = std::hypot(p.y(), p.z());
    double th = std::atan2(-p.y(), -p.z());
    if (th < 0) th += 2 * kPi;
    if (th < 30 * kPi / 180 || th > 100 * kPi / 180 || r < Rc - 1e-3) continue;
    // The direction of increasing theta at (y, z) = (-r sin th, -r cos th).
    const Eigen::Vector3d t(0, -std::cos(th), std::sin(th));
    slip += std::abs(f.velocity_m_s[0].dot(t) - w * r);
    ++out.riding_steps;
  }
  out.mean_slip_m_s = out.riding_steps ? slip / out.riding_steps : NAN;
  return out;
}

}  // namespace

TEST_SUITE("bullet") {
  TEST_CASE("the turning liner carries a ball without slip at every step from 1/250 to 1/10 000 s") {
    for (double dt : {1.0 / 250, 1.0 / 1000, 1.0 / 5000, 1.0 / 10000}) {
      const Ride r = ride(single_ball(dt));
      INFO("dt = " << dt << " s: " << r.riding_steps << " riding steps, mean slip " << r.mean_slip_m_s << " m/s");
      MESSAGE("exact drum velocity, dt " << dt << " s: mean slip " << r.mean_slip_m_s << " m/s over " << r.riding_steps << " steps");
      REQUIRE(r.riding_steps > 20);
      CHECK(r.mean_slip_m_s < 0.005);  // the shell moves at 1.17 m/s
    }
  }

  TEST_CASE("Bullet's own drum velocity (derived from the change of pose) is zero at 1/5000 s in single precision") {
    // The mechanism of the old non-convergence, kept reproducible: with engine.bullet.drum_velocity =
    // "derived" the liner turns under the ball without carrying it once omega dt < ~7e-4 rad.
    const Scene s = single_ball(1.0 / 5000, {"engine.bullet.drum_velocity=derived"});
    auto e = make_engine(s, build_charge(s));
    if (e->info().precision != "float32") return;  // double precision derives the velocity exactly
    const Ride r = ride(s);
    // On a 72-stave shell the facets still push the ball up by their positions alone, but the liner slides
    // under it (measured 0.069 m/s mean slip, against < 1 mm/s with the exact velocity).
    INFO("derived drum velocity at 1/5000 s: " << r.riding_steps << " riding steps, mean slip " << r.mean_slip_m_s << " m/s");
    CHECK(r.mean_slip_m_s > 0.03);
  }

  TEST_CASE("a single ball locked to the liner detaches where cos(alpha) = omega^2 R_c / g at 1/1000 ... 1/10 000 s (Bullet)") {
    // The theory's premise in Bullet; the DEM's version of this test is in test_dem.cpp. A 72-stave shell:
    // on 360 staves (2.2 mm half-width, far narrower than the ball) Bullet's compound narrowphase misses
    // the face under a sliding ball for ~100 steps and then kicks it off (docs/bullet.md, "Bullet at any time step").
    for (double dt : {1.0 / 1000, 1.0 / 2000, 1.0 / 5000, 1.0 / 10000}) {
      std::ostringstream label;
      label << "Bullet single ball, dt " << dt << " s";
      millsim::test::check_single_ball_detachment(single_ball(dt), 0.015, 4.0, label.str());
    }
  }

  TEST_CASE("a ball carried by a lifter face leaves it at the same angle at 1/1000 and 1/10 000 s, and where the DEM's does") {
    // One 30 mm ball in the laboratory drum with its 8 lifter bars (friction 0.5, restitution 0.3): the
    // ball rides in the corner of a bar and the shell. Measured: Bullet 168.96 deg (1/1000 s), 168.26
    // (1/10 000 s), the DEM 168.83.
    auto detach = [](const std::vector<std::string>& extra) {
      std::vector<std::string> sets = {"charge.ball_diameter_min_m=0.03",
                                       "charge.ball_diameter_max_m=0.03",
                                       "charge.ball_load_kg=0.6",
                                       "run.settle_s=0.3",
                                       "run.startup_s=0.6",
                                       "run.duration_s=6.0"};
      sets.insert(sets.end(), extra.begin(), extra.end());
      RunOptions ro;
      const RunOutcome out = run_scene(load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", sets), ro);
      REQUIRE_FALSE(out.failed);
      REQUIRE(out.summary.count("flights") >= 3);
      return out.summary.number("detach_theta_median_deg");
    };
    const double coarse = detach({"engine.kind=bullet", dt_set(1.0 / 1000)});
    const double fine = detach({"engine.kind=bullet", dt_set(1.0 / 10000)});
    const double dem = detach({"engine.kind=dem"});
    INFO("lifter detachment: Bullet " << coarse << " deg (1/1000 s), " << fine << " deg (1/10 000 s); DEM " << dem << " deg");
    CHECK(std::abs(coarse - fine) < 1.5);
    CHECK(std::abs(fine - dem) < 1.5);
  }
}
