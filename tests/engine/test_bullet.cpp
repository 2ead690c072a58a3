// The Bullet engine: restitution as set, free fall, resting bed, torque balance, determinism.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "engine/bullet/bullet_engine.h"
#include "engine_helpers.h"
#include "run/runner.h"
#include "scene/scene_loader.h"

using namespace millsim;
using namespace millsim::test;

TEST_SUITE("bullet") {
  TEST_CASE(
      "restitution: two balls of mass ratio 1 and 100, and a ball on a wall, at 0.3-7 m/s, within +-0.03, at every step from 1/250 to 1/10 000 s") {
    for (double dt : {0.0, 1.0 / 250, 1.0 / 1000, 1.0 / 10000}) {  // the automatic step and the ladder 1/250 ... 1/10 000 s
      for (double e_set : {0.3, 0.6, 0.9}) {
        Scene s = collision_scene(EngineKind::Bullet, e_set);
        s.engine.dt_s = dt;
        for (double v : {0.3, 1.0, 3.0, 7.0})
          for (double gap : {0.0107, 0.0123, 0.0151}) {  // three phases of the first contact within a step
            for (double ratio : {1.0, 100.0}) {
              const Collision c = two_ball_collision(s, v, ratio, 0.025, 0.5, gap);
              INFO("dt = " << dt << ", e_set = " << e_set << ", v = " << v << " m/s, gap " << gap << ", mass ratio " << ratio
                           << ": e = " << c.restitution);
              CHECK(std::abs(c.restitution - e_set) <= 0.03);
            }
            const Collision w = wall_drop(s, v, 0.025, 0.5, gap);
            INFO("wall: dt = " << dt << ", e_set = " << e_set << ", v = " << v << " m/s, gap " << gap << ": e = " << w.restitution);
            CHECK(std::abs(w.restitution - e_set) <= 0.03);
          }
      }
    }
  }

  TEST_CASE("restitution 0: the bounce stays small (Baumgarte pushes the impact overlap out)") {
    Scene s = collision_scene(EngineKind::Bullet, 0.0);
    for (double v : {1.0, 7.0}) {
      const Collision w = wall_drop(s, v);
      CHECK(w.restitution < 0.2);
    }
  }

  TEST_CASE("free fall: a ball in the drum falls as z0 - g t^2 / 2") {
    Scene s = collision_scene(EngineKind::Bullet, 0.3, 0.5, 9.81);
    s.engine.dt_s = 1.0 / 1000;
    Charge c = charge_of({ball({0, 0, 0.3}, 0.02, 0.3)});
    auto e = make_engine(s, c);
    for (int i = 0; i < 200; ++i) e->step();
    const double t = 200 * 1e-3;
    // Semi-implicit Euler: z = z0 - g dt^2 n (n + 1) / 2, v = -g t, to the round-off of Bullet's precision.
    const double tol = e->info().precision == "float32" ? 2e-6 : 1e-12;
    CHECK(e->frame().velocity_m_s[0].z() == doctest::Approx(-9.81 * t).epsilon(tol));
    CHECK(e->frame().position_m[0].z() == doctest::Approx(0.3 - 9.81 * 1e-6 * 200 * 201 / 2).epsilon(100 * tol));
    CHECK(std::abs(e->frame().position_m[0].z() - (0.3 - 0.5 * 9.81 * t * t)) < 9.81 * 1e-3 * t);  // O(dt) of the exact parabola
  }

  TEST_CASE("a resting bed stays still: the lab mill settled with the drum at rest, at the automatic step and at 1/5000 s") {
    // Measured mean creep over 0.3 s: 0.79 mm (1/250 s), 0.31 mm (1/1000 s), 0.15 mm (1/5000 s), 0.11 mm (1/10 000 s).
    for (const char* step : {"engine.dt_s=0", "engine.dt_s=0.0002"}) {
      INFO(step);
      const Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {"run.settle_s=2.0", step});
      const Charge c = build_charge(s);
      auto e = make_engine(s, c);
      while (e->frame().time_s < -0.3) e->step();
      const auto p0 = e->frame().position_m;
      double max_overlap = 0;
      const double dt = e->info().dt_s;
      while (e->frame().time_s + dt < 0) {  // stop before the step in which the drum starts
        e->step();
        max_overlap = std::max(max_overlap, e->frame().max_overlap_rel);
      }
      double disp = 0, speed = 0;
      for (size_t i = 0; i < p0.size(); ++i) {
        disp += (e->frame().position_m[i] - p0[i]).norm();
        speed += e->frame().velocity_m_s[i].norm();
      }
      disp /= p0.size();
      speed /= p0.size();
      CHECK(disp < 1e-3);   // mean creep over the last 0.3 s below 1 mm
      CHECK(speed < 0.01);  // mean speed below 1 cm/s
      CHECK(max_overlap < 0.1);
    }
  }
}

TEST_CASE("torque balance: drum torque = gravity torque - dL/dt on the lab mill" * doctest::test_suite("bullet")) {
  RunOptions o;
  const RunOutcome r = run_scene(lab_short(), o);
  const auto& j = r.summary;
  CHECK_FALSE(r.failed);
  CHECK(j.number("torque_balance_rel_error") < 0.01);
  CHECK(j.number("torque_balance_max_interval_rel_error") < 0.05);
  // The charge is lifted on the -y side: its centre of mass lies at y < 0 and the drive power is positive.
  CHECK(j.number("com_y_m") < -0.01);
  CHECK(j.number("power_W_per_m") > 0);
  CHECK(j.count("escaped") == 0);
}

TEST_CASE("determinism: the same scene and seed give the same final state, bit for bit" * doctest::test_suite("bullet")) {
  RunOptions o;
  const Scene s = lab_short({"run.duration_s=0.3", "run.startup_s=0.1", "run.spinup_s=0.1"});
  const RunOutcome a = run_scene(s, o);
  const RunOutcome b = run_scene(s, o);
  CHECK(a.state_hash == b.state_hash);
  CHECK(a.summary.number("power_W_per_m") == b.summary.number("power_W_per_m"));
  const RunOutcome c = run_scene(lab_short({"run.duration_s=0.3", "run.startup_s=0.1", "run.spinup_s=0.1", "run.seed=8"}), o);
  CHECK(c.state_hash != a.state_hash);
}

TEST_CASE("settings belong to the engine: two Bullet engines of one process with other settings, stepped in turn, "
          "each give the state they give alone" * doctest::test_suite("bullet")) {
  // Bullet keeps its contact thresholds and callbacks in library globals; each engine sets them to its own
  // values when it builds and steps, and its callbacks read the restitution correction from its own table.
  const Scene a_scene = lab_short();
  const Scene b_scene = lab_short({"engine.bullet.contact_breaking_threshold_m=0.004", "engine.bullet.erp=0.4",
                                   "engine.bullet.restitution_velocity_threshold_m_s=0.2", "engine.bullet.split_penetration_threshold_m=-0.004"});
  const Charge a_charge = build_charge(a_scene), b_charge = build_charge(b_scene);
  constexpr int kSteps = 300;
  auto alone = [&](const Scene& s, const Charge& c) {
    auto e = make_engine(s, c);
    for (int i = 0; i < kSteps; ++i) e->step();
    return state_hash(e->frame());
  };
  const std::string a_alone = alone(a_scene, a_charge), b_alone = alone(b_scene, b_charge);
  REQUIRE(a_alone != b_alone);  // the settings matter for this charge
  auto a = make_engine(a_scene, a_charge);
  auto b = make_engine(b_scene, b_charge);  // built last: before, its values were everyone's
  for (int i = 0; i < kSteps; ++i) {
    a->step();
    b->step();
  }
  CHECK(state_hash(a->frame()) == a_alone);
  CHECK(state_hash(b->frame()) == b_alone);
}

TEST_CASE("golden state hash of a small scene (Box2D-style determinism check)" * doctest::test_suite("bullet")) {
  // The committed hash pins the whole pipeline (scene defaults, charge builder, engine settings) for this
  // build's Bullet precision. A deliberate change to any of them updates it:
  //   MILLSIM_UPDATE_GOLDEN=1 ./build/tests/millsim_tests -ts=bullet -tc="golden*"
  // Last changed when the uniform-grid broadphase became the default (docs/bullet.md, "The uniform-grid
  // broadphase"): the same pairs as sweep-and-prune's, but new ones join the pair cache in another order
  // between its sorts, so the solver meets some contacts in another order; the state changes in the last
  // bits, not the physics (paper fill-0 observables agree within their standard errors, same section).
  // With engine.bullet.broadphase = "sap" the state is bit for bit the previous default's.
  RunOptions o;
  const Scene s = lab_short({"run.duration_s=0.3", "run.startup_s=0.1", "run.spinup_s=0.1"});
  const RunOutcome r = run_scene(s, o);
  auto e = make_engine(s, build_charge(s));
  const std::string path = std::string(MILLSIM_SCENES_DIR) + "/../tests/golden/lab_short_bullet_" + e->info().precision + ".txt";
  if (std::getenv("MILLSIM_UPDATE_GOLDEN")) {
    std::ofstream(path) << r.state_hash << "\n";
  }
  std::ifstream f(path);
  std::string golden;
  f >> golden;
  INFO("golden file " << path << " (regenerate with MILLSIM_UPDATE_GOLDEN=1 after a deliberate change)");
  CHECK(r.state_hash == golden);
}
