// The charge builder: mass, no overlaps, all inside, deterministic.
#include <doctest/doctest.h>

#include <cmath>

#include "charge/charge.h"
#include "scene/scene_loader.h"

using namespace millsim;

namespace {

void check_charge(const Scene& s, const Charge& c) {
  const double R_free = free_radius(s.mill);
  const double half = 0.5 * s.run.slice_length_m;
  int overlaps = 0, outside = 0;
  for (size_t i = 0; i < c.particles.size(); ++i) {
    const auto& p = c.particles[i];
    if (std::hypot(p.position_m.y(), p.position_m.z()) + p.radius_m > R_free + 1e-12) ++outside;
    if (std::abs(p.position_m.x()) + p.radius_m > half) ++outside;
    for (size_t j = i + 1; j < c.particles.size(); ++j) {
      const auto& q = c.particles[j];
      if ((p.position_m - q.position_m).squaredNorm() < std::pow(p.radius_m + q.radius_m, 2)) ++overlaps;
    }
  }
  CHECK(overlaps == 0);
  CHECK(outside == 0);
}

}  // namespace

TEST_SUITE("charge") {
  TEST_CASE("lab mill: ball mass within 1 % of the target, sizes in range, no overlap, inside") {
    const Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml");
    const Charge c = build_charge(s);
    CHECK(c.report.balls > 100);
    CHECK(std::abs(c.report.ball_mass_kg / c.report.ball_target_kg - 1) < 0.01);
    CHECK(c.report.ball_target_kg == doctest::Approx(95.0 * 0.1 / 0.5));
    CHECK(c.report.coal == 0);
    for (const auto& p : c.particles) {
      CHECK(p.species == Species::Ball);
      CHECK(p.radius_m >= 0.01);
      CHECK(p.radius_m <= 0.015);
    }
    check_charge(s, c);
  }

  TEST_CASE("paper 15 % slice: ~3000 balls, coal from Eq. (1), masses within 1 %") {
    const Scene s = load_scene(MILLSIM_SCENES_DIR "/paper/fill15.toml", {"run.slice_length_m=0.1"});
    const Charge c = build_charge(s);
    CHECK(std::abs(c.report.ball_mass_kg / c.report.ball_target_kg - 1) < 0.01);
    CHECK(std::abs(c.report.coal_mass_kg / c.report.coal_target_kg - 1) < 0.01);
    // Eq. (1): coal bulk = 0.15 (V_mill - V_ball), per 0.1 m of the 6 m mill.
    const double v_mill = M_PI * 1.75 * 1.75 * 6.0;
    const double v_ball = 38000.0 / (7800.0 * 0.6);
    CHECK(c.report.coal_bulk_m3 == doctest::Approx(0.15 * (v_mill - v_ball) * 0.1 / 6.0));
    CHECK(c.report.balls == doctest::Approx(2981 * 0.4).epsilon(0.03));
    check_charge(s, c);
  }

  TEST_CASE("discrete ball classes follow their mass fractions") {
    const Scene s = load_scene_text(R"(
      [mill]
      diameter_m = 0.6
      length_m = 0.5
      speed_frac_critical = 0.7
      [charge]
      ball_load_kg = 120.0
      ball_classes = [ { diameter_m = 0.03, mass_fraction = 0.75 }, { diameter_m = 0.02, mass_fraction = 0.25 } ]
      [run]
      slice_length_m = 0.1
    )",
                                    "classes.toml");
    const Charge c = build_charge(s);
    double m30 = 0, m20 = 0;
    for (const auto& p : c.particles) (p.radius_m > 0.012 ? m30 : m20) += p.mass_kg;
    CHECK(m30 / (m30 + m20) == doctest::Approx(0.75).epsilon(0.02));
    CHECK(std::abs(c.report.ball_mass_kg / c.report.ball_target_kg - 1) < 0.01);
    check_charge(s, c);
  }

  TEST_CASE("same seed -> same particles; another seed -> other particles") {
    const Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml");
    const Charge a = build_charge(s), b = build_charge(s);
    REQUIRE(a.particles.size() == b.particles.size());
    bool same = true;
    for (size_t i = 0; i < a.particles.size(); ++i)
      same = same && a.particles[i].position_m == b.particles[i].position_m && a.particles[i].radius_m == b.particles[i].radius_m;
    CHECK(same);
    const Scene s2 = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {"run.seed=8"});
    const Charge c = build_charge(s2);
    bool differs = c.particles.size() != a.particles.size();
    for (size_t i = 0; !differs && i < a.particles.size(); ++i) differs = a.particles[i].radius_m != c.particles[i].radius_m;
    CHECK(differs);
  }

  TEST_CASE("no [charge.coal] section -> no coal particles") {
    const Scene s = load_scene(MILLSIM_SCENES_DIR "/paper/fill0.toml", {"run.slice_length_m=0.1"});
    CHECK_FALSE(s.coal.present);
    CHECK(build_charge(s).report.coal == 0);
  }
}

TEST_SUITE("charge") {
  TEST_CASE("premixed coal: the paper's 15 % in the gaps of a spread ball lattice, masses within 1 %, no overlap") {
    const std::vector<std::string> set = {"run.slice_length_m=0.1"};
    const Scene stacked = load_scene(MILLSIM_SCENES_DIR "/paper/fill15.toml", set);
    std::vector<std::string> pm = set;
    pm.push_back("charge.coal.placement=\"premixed\"");
    const Scene mixed = load_scene(MILLSIM_SCENES_DIR "/paper/fill15.toml", pm);
    const Charge a = build_charge(stacked), b = build_charge(mixed);
    CHECK(a.report.ball_spread == 1.0);
    CHECK(b.report.ball_spread >= 1.0);
    CHECK(b.report.ball_spread < 2.0);
    CHECK(b.report.balls == a.report.balls);
    CHECK(b.report.coal == a.report.coal);
    CHECK(std::abs(b.report.coal_mass_kg / b.report.coal_target_kg - 1) < 0.01);
    check_charge(mixed, b);
    // Where the coal is: stacked, nearly all of it above the highest ball centre but a layer; premixed, nearly
    // all of it below the highest ball.
    const auto coal_below_top_ball = [](const Charge& c) {
      double z_top = -1e9;
      for (const auto& p : c.particles)
        if (p.species == Species::Ball) z_top = std::max(z_top, p.position_m.z());
      int below = 0, n = 0;
      for (const auto& p : c.particles)
        if (p.species == Species::Coal) {
          ++n;
          below += p.position_m.z() < z_top;
        }
      return static_cast<double>(below) / n;
    };
    CHECK(coal_below_top_ball(a) < 0.05);
    CHECK(coal_below_top_ball(b) > 0.95);
    // Same seed, same premixed charge.
    const Charge b2 = build_charge(mixed);
    REQUIRE(b2.particles.size() == b.particles.size());
    bool same = true;
    for (size_t i = 0; i < b.particles.size(); ++i) same = same && b.particles[i].position_m == b2.particles[i].position_m;
    CHECK(same);
  }
}

TEST_SUITE("charge") {
  TEST_CASE("premixed coal is mixed through the ball bed at any fill level; a fill that needs a spread lattice gets one") {
    const auto mean_z = [](const Charge& c, Species sp) {
      double z = 0;
      int n = 0;
      for (const auto& p : c.particles)
        if (p.species == sp) z += p.position_m.z(), ++n;
      return z / n;
    };
    for (const std::string fill : {"5", "15", "25"}) {
      CAPTURE(fill);
      const Scene s = load_scene(MILLSIM_SCENES_DIR "/paper/fill15.toml",
                                 {"run.slice_length_m=0.09", std::string("charge.coal.fill_pct=") + fill, "charge.coal.placement=\"premixed\""});
      const Charge c = build_charge(s);
      MESSAGE("fill ", fill, " %: spread ", c.report.ball_spread, ", mean z balls ", mean_z(c, Species::Ball), " coal ", mean_z(c, Species::Coal));
      CHECK(std::abs(mean_z(c, Species::Coal) - mean_z(c, Species::Ball)) < 0.05);
      check_charge(s, c);
      if (fill == "25") CHECK(c.report.ball_spread > 1.0);  // the loose lattice's gaps hold ~20 % fill of this coal
    }
  }
}
