// Automatic values (scene/automatic_values.h): what each key left at 0 (or "auto") resolves to, for sample scenes.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "scene/automatic_values.h"
#include "scene/scene_loader.h"

using namespace millsim;

namespace {

constexpr double kNone = std::numeric_limits<double>::infinity();  // a species the charge lacks

/// The paper mill (scenes/paper/mill.toml) with overrides.
Scene paper_mill(const std::vector<std::string>& sets = {}) { return load_scene(MILLSIM_SCENES_DIR "/paper/mill.toml", sets); }

}  // namespace

TEST_SUITE("scene") {
  TEST_CASE("automatic: Bullet's step covers half the smallest ball radius and a quarter of the smallest coal radius at the impact speed") {
    const Scene s = paper_mill();
    REQUIRE(s.engine.dt_s == 0);
    // v = sqrt((omega R)^2 + 2 g R) in the paper mill: omega = 1.8399 rad/s, R = 1.75 m.
    const double v_shell = s.mill.speed_rad_s * 1.75, v = std::sqrt(v_shell * v_shell + 2 * 9.81 * 1.75);
    CHECK(v == doctest::Approx(6.686).epsilon(1e-3));
    CHECK(bullet_automatic_dt_s(s, 0.02, 0.01) == doctest::Approx(0.25 * 0.01 / v));  // coal sets it
    CHECK(bullet_automatic_dt_s(s, 0.02, kNone) == doctest::Approx(0.5 * 0.02 / v));  // balls only
    CHECK(bullet_automatic_dt_s(s, kNone, 0.01) == doctest::Approx(0.25 * 0.01 / v));  // coal only
    // An empty charge takes half the smallest ball diameter of the scene (0.04 m) for the balls.
    CHECK(bullet_automatic_dt_s(s, kNone, kNone) == bullet_automatic_dt_s(s, 0.02, kNone));
    // Large particles: the step stops at 1/500 s.
    CHECK(bullet_automatic_dt_s(s, 1.0, kNone) == kBulletMaxAutomaticDt_s);
    CHECK(kBulletMaxAutomaticDt_s == 1.0 / 500);
    // engine.bullet.coal_step_fraction is the coal's part.
    CHECK(bullet_automatic_dt_s(paper_mill({"engine.bullet.coal_step_fraction=0.1"}), 0.02, 0.01) == doctest::Approx(0.1 * 0.01 / v));
    CHECK(std::string(kBulletAutomaticDtRule).find("engine.bullet.coal_step_fraction") != std::string::npos);
  }

  TEST_CASE("automatic: Bullet's solver iterations are 10, or 20 with coal, unless set") {
    const Scene s = paper_mill();
    REQUIRE(s.engine.bullet.solver_iterations == 0);
    CHECK(bullet_solver_iterations(s.engine.bullet, false) == 10);
    CHECK(bullet_solver_iterations(s.engine.bullet, true) == 20);
    const Scene set = paper_mill({"engine.bullet.solver_iterations=7"});
    CHECK(bullet_solver_iterations(set.engine.bullet, false) == 7);
    CHECK(bullet_solver_iterations(set.engine.bullet, true) == 7);
  }

  TEST_CASE("automatic: the DEM's step is engine.dem.dt_fraction of the shortest contact") {
    CHECK(dem_stable_dt_s(paper_mill().engine.dem, 1e-3) == doctest::Approx(1e-4));
    CHECK(dem_stable_dt_s(paper_mill({"engine.dem.dt_fraction=0.05"}).engine.dem, 2e-3) == doctest::Approx(1e-4));
  }

  TEST_CASE("automatic: the DEM runs on every thread OpenMP offers unless engine.dem.threads is set") {
    CHECK(dem_threads(paper_mill().engine.dem, 6) == 6);
    CHECK(dem_threads(paper_mill({"engine.dem.threads=3"}).engine.dem, 6) == 3);
  }

  TEST_CASE("automatic: the DEM's skin is the smallest radius within a 2x size range, else half of it; LIGGGHTS' a quarter") {
    const DemSettings d = paper_mill().engine.dem;
    REQUIRE(d.skin_m == 0);
    CHECK(dem_skin_m(d, 0.02, 0.03) == 0.02);  // balls of 40-60 mm
    CHECK(dem_skin_m(d, 0.02, 0.04) == 0.02);  // exactly 2x
    CHECK(dem_skin_m(d, 0.01, 0.03) == 0.005);  // coal and balls
    CHECK(dem_skin_m(paper_mill({"engine.dem.skin_m=0.004"}).engine.dem, 0.01, 0.03) == 0.004);
    const Scene s = paper_mill();
    CHECK(liggghts_skin_m(s, 0.01) == 0.0025);
    CHECK(liggghts_skin_m(s, kNone) == doctest::Approx(0.25 * 0.025));  // empty: a quarter of the mean ball radius (40-60 mm balls)
    CHECK(liggghts_skin_m(paper_mill({"engine.dem.skin_m=0.004"}), 0.01) == 0.004);
  }

  TEST_CASE("automatic: the DEM's vector kernel runs where the CPU has AVX2 unless engine.dem.kernel is \"scalar\"") {
    const DemSettings d = paper_mill().engine.dem;
    REQUIRE(d.kernel == DemKernel::Auto);
    CHECK(dem_vector_kernel(d, true));
    CHECK_FALSE(dem_vector_kernel(d, false));
    CHECK_FALSE(dem_vector_kernel(paper_mill({"engine.dem.kernel=\"scalar\""}).engine.dem, true));
  }
}
