// The paper's theory (Sect. 2, Table 1, Fig. 3) against the one row the paper prints.
#include <doctest/doctest.h>

#include <cmath>

#include "scene/scene_loader.h"
#include "theory/theory.h"

using namespace millsim;

namespace {
Scene paper_mill() { return load_scene(MILLSIM_SCENES_DIR "/paper/mill.toml"); }
}  // namespace

TEST_SUITE("theory") {
  TEST_CASE("shell angle convention: from C in the rotation direction") {
    CHECK(shell_theta_deg(0.0, -1.0) == doctest::Approx(0.0));
    CHECK(shell_theta_deg(-1.0, 0.0) == doctest::Approx(90.0));  // the lifting (-y) side comes first
    CHECK(shell_theta_deg(0.0, 1.0) == doctest::Approx(180.0));
    CHECK(shell_theta_deg(1.0, 0.0) == doctest::Approx(270.0));
    CHECK(shell_theta_deg(0.83, -1.54) == doctest::Approx(331.68).epsilon(1e-4));
  }

  TEST_CASE("the 15 % row with the paper's rounding reproduces the printed D, B and theta") {
    const TheoryPoint p = theory_at_fill(paper_mill(), 0.15, CosAlphaRounding::Paper);
    CHECK(p.cos_alpha == doctest::Approx(0.60));
    CHECK(std::abs(p.D.x() - 0.35) <= 0.005);
    CHECK(std::abs(p.D.y() - (-0.65)) <= 0.005);
    CHECK(std::abs(p.B.x() - 0.83) <= 0.005);
    CHECK(std::abs(p.B.y() - (-1.54)) <= 0.005);
    CHECK(std::abs(p.theta_deg - 331.7) <= 0.1);
    CHECK(p.lands_on_bed);
  }

  TEST_CASE("the exact model: cos alpha = omega^2 R / g, 15 % bed surface at z = -0.649 m") {
    const Scene s = paper_mill();
    const TheoryPoint p = theory_at_fill(s, 0.15, CosAlphaRounding::Exact);
    CHECK(p.cos_alpha == doctest::Approx(s.mill.speed_rad_s * s.mill.speed_rad_s * 1.75 / 9.81));
    CHECK(p.cos_alpha == doctest::Approx(0.6039).epsilon(2e-4));
    CHECK(std::abs(p.bed.surface_z_m - (-0.649)) <= 0.002);
    CHECK(p.bed.area_fraction == doctest::Approx(0.270).epsilon(0.005));
    CHECK(p.bed.height_m == doctest::Approx(1.101).epsilon(0.002));
    // The reconstruction's exact-model row: D ~ (0.37, -0.65), theta ~ 330.4 deg.
    CHECK(p.D.x() == doctest::Approx(0.37).epsilon(0.03));
    CHECK(p.theta_deg == doctest::Approx(330.4).epsilon(0.0005));
  }

  TEST_CASE("G lies on the shell, the launch velocity is omega R and tangent, D on the bed surface") {
    const Scene s = paper_mill();
    for (double fill : {0.0, 0.05, 0.10, 0.15}) {
      const TheoryPoint p = theory_at_fill(s, fill, CosAlphaRounding::Exact);
      CHECK(p.G.norm() == doctest::Approx(1.75));
      CHECK(p.vG.norm() == doctest::Approx(s.mill.speed_rad_s * 1.75));
      CHECK(std::abs(p.G.dot(p.vG)) < 1e-9);
      CHECK(p.D.y() == doctest::Approx(p.bed.surface_z_m));
      CHECK(p.B.norm() == doctest::Approx(1.75));
      // D lies on the parabola from G.
      const double t = p.flight_time_s;
      CHECK(p.D.x() == doctest::Approx(p.G.x() + p.vG.x() * t));
      CHECK(p.D.y() == doctest::Approx(p.G.y() + p.vG.y() * t - 0.5 * 9.81 * t * t));
      // Energy: impact speed from the drop.
      CHECK(p.impact_speed_m_s * p.impact_speed_m_s == doctest::Approx(p.vG.squaredNorm() + 2 * 9.81 * (p.G.y() - p.D.y())));
    }
  }

  TEST_CASE("theta falls as the fill level rises") {
    const Scene s = paper_mill();
    // The exact model on a fine grid up to the axis.
    double prev = 400;
    for (double fill = 0.0; fill <= 0.41; fill += 0.005) {
      const double t = theory_at_fill(s, fill, CosAlphaRounding::Exact).theta_deg;
      CHECK(t < prev);
      prev = t;
    }
    // The paper's rounding (D to 0.01 m) is too coarse for a fine grid; check the paper's four fills.
    prev = 400;
    for (double fill : {0.0, 0.05, 0.10, 0.15}) {
      const double t = theory_at_fill(s, fill, CosAlphaRounding::Paper).theta_deg;
      CHECK(t < prev);
      prev = t;
    }
  }

  TEST_CASE("above critical speed there is no detachment: cos alpha clamps to 1") {
    CHECK(detachment_cos_alpha(10.0, 1.75, 9.81, CosAlphaRounding::Exact) == 1.0);
  }
}
