// Size distributions (docs/size_distributions.md): the table's classes and their sampling law, Rosin-Rammler,
// the charge builder meeting each class's mass, psd.csv, d50 in the summary, and the scene's refusals.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "charge/charge.h"
#include "charge/psd_csv.h"
#include "cli_helpers.h"
#include "scene/scene_loader.h"
#include "scene/scene_schema.h"
#include "scene/size_distribution.h"
#include "util/error.h"
#include "util/random.h"

namespace fs = std::filesystem;
using namespace millsim;

namespace {

double sphere_mass(double d, double rho) { return rho * std::numbers::pi / 6 * d * d * d; }

/// The lab mill with a ball size table and Rosin-Rammler coal, and any overrides after.
Scene lab_distributed(const std::vector<std::string>& more = {}) {
  std::vector<std::string> sets = {"charge.ball_size_table=[[0.02, 0.0], [0.024, 0.3], [0.027, 0.7], [0.03, 1.0]]",
                                   "charge.coal.fill_pct=20",
                                   "charge.coal.rosin_rammler={d63_m = 0.008, n = 2.0, diameter_min_m = 0.005, diameter_max_m = 0.012, classes = 4}"};
  sets.insert(sets.end(), more.begin(), more.end());
  return load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", sets);
}

std::string refusal(const std::vector<std::string>& sets) {
  try {
    load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_SUITE("charge") {
  TEST_CASE("size table: classes between the points; a class's draws spread its mass evenly over the diameter, as the table's straight line") {
    const SizeTable t = {{0.01, 0.0}, {0.02, 0.25}, {0.04, 1.0}};
    const auto c = size_classes(t);
    REQUIRE(c.size() == 2);
    CHECK(c[1].diameter_lo_m == 0.02);
    CHECK(c[1].mass_fraction == doctest::Approx(0.75));
    // 200 000 draws of class 1: the mass in each quarter of its diameter range is a quarter of the whole.
    Rng rng(7);
    double quarter[4] = {0, 0, 0, 0}, total = 0, count = 0;
    for (int i = 0; i < 200000; ++i) {
      const double d = class_diameter_m(c[1], rng.uniform(0.0, 1.0));
      REQUIRE(d >= 0.02);
      REQUIRE(d <= 0.04);
      const double m = sphere_mass(d, 1000);
      quarter[std::min(3, int((d - 0.02) / 0.005))] += m;
      total += m;
      count += 1;
    }
    for (double q : quarter) CHECK(q / total == doctest::Approx(0.25).epsilon(0.02));
    // The particles per kg of the class: the draws' count over their mass.
    CHECK(class_particles_per_kg(c[1], 1000) == doctest::Approx(count / total).epsilon(0.01));
    CHECK(table_diameter_at_m(t, 0.25) == doctest::Approx(0.02));
    CHECK(table_diameter_at_m(t, 0.625) == doctest::Approx(0.03));
  }

  TEST_CASE("Rosin-Rammler: the cut law as classes of equal diameter ratio, its ends 0 and 1, its shape the law's") {
    const SizeTable t = rosin_rammler_table(0.01, 1.5, 0.004, 0.02, 8);
    REQUIRE(t.size() == 9);
    CHECK(t.front().diameter_m == 0.004);
    CHECK(t.back().diameter_m == 0.02);
    CHECK(t.front().cum_mass_fraction == 0);
    CHECK(t.back().cum_mass_fraction == 1);
    const auto F = [](double d) { return 1 - std::exp(-std::pow(d / 0.01, 1.5)); };
    for (size_t i = 1; i + 1 < t.size(); ++i) {
      CHECK(t[i].diameter_m / t[i - 1].diameter_m == doctest::Approx(std::pow(5.0, 1.0 / 8)));
      CHECK(t[i].cum_mass_fraction == doctest::Approx((F(t[i].diameter_m) - F(0.004)) / (F(0.02) - F(0.004))));
    }
  }

  TEST_CASE("charge builder: a ball size table and Rosin-Rammler coal, each class's mass met to one particle, sizes in their classes") {
    const Scene s = lab_distributed();
    const Charge c = build_charge(s);
    const ChargeReport& r = c.report;
    REQUIRE(r.ball_classes.size() == 3);
    REQUIRE(r.coal_classes.size() == 4);
    long balls = 0, coal = 0;
    for (const SizeClassReport& k : r.ball_classes) {
      CAPTURE(k.diameter_lo_m);
      CHECK(std::abs(k.built_kg - k.target_kg) <= 0.5 * sphere_mass(k.diameter_hi_m, s.balls.density_kg_m3) + 1e-12);
      balls += k.count;
    }
    for (const SizeClassReport& k : r.coal_classes) {
      CAPTURE(k.diameter_lo_m);
      CHECK(k.count > 0);
      CHECK(std::abs(k.built_kg - k.target_kg) <= 0.5 * sphere_mass(k.diameter_hi_m, s.coal.density_kg_m3) + 1e-12);
      coal += k.count;
    }
    CHECK(balls == r.balls);
    CHECK(coal == r.coal);
    CHECK(r.ball_classes[1].target_fraction == doctest::Approx(0.4));
    for (const Particle& p : c.particles) {
      if (p.species == Species::Ball) {
        CHECK(2 * p.radius_m >= 0.02);
        CHECK(2 * p.radius_m <= 0.03);
      } else {
        CHECK(2 * p.radius_m >= 0.005);
        CHECK(2 * p.radius_m <= 0.012);
      }
    }
    // The built d50 against the table's (within a class's width).
    CHECK(built_d50_m(c, Species::Ball) == doctest::Approx(table_diameter_at_m(s.balls.size_table, 0.5)).epsilon(0.05));
    CHECK(built_d50_m(c, Species::Coal) == doctest::Approx(table_diameter_at_m(s.coal.sizes(), 0.5)).epsilon(0.1));
    // The same scene and seed build the same charge.
    const Charge again = build_charge(s);
    REQUIRE(again.particles.size() == c.particles.size());
    bool same = true;
    for (size_t i = 0; i < c.particles.size(); ++i)
      same = same && again.particles[i].radius_m == c.particles[i].radius_m && again.particles[i].position_m == c.particles[i].position_m;
    CHECK(same);
  }

  TEST_CASE("psd.csv: one row per class and species, targets and built shares, cumulative to 1") {
    const Charge c = build_charge(lab_distributed());
    const std::string path = (fs::temp_directory_path() / "millsim_psd_test.csv").string();
    write_psd_csv(path, c.report);
    std::ifstream in(path);
    std::string header, line;
    std::getline(in, header);
    CHECK(header ==
          "species,class,diameter_lo_m,diameter_hi_m,target_mass_fraction,target_mass_kg,built_mass_kg,built_mass_fraction,count,cum_target_fraction,"
          "cum_built_fraction");
    int rows = 0;
    std::vector<std::string> last;
    while (std::getline(in, line)) {
      ++rows;
      std::stringstream ss(line);
      last.clear();
      for (std::string f; std::getline(ss, f, ',');) last.push_back(f);
    }
    CHECK(rows == 7);
    REQUIRE(last.size() == 11);
    CHECK(last[0] == "1");
    CHECK(std::stod(last[9]) == doctest::Approx(1.0));
    CHECK(std::stod(last[10]) == doctest::Approx(1.0));
    fs::remove(path);
  }

  TEST_CASE("size distributions: the scene refuses bad tables and laws, naming the key and what is allowed") {
    const std::string table = "charge.ball_size_table=";
    CHECK(refusal({table + "[[0.02, 0.0], [0.02, 1.0]]"}).find("charge.ball_size_table[1]: diameter 0.02 m is not above") != std::string::npos);
    CHECK(refusal({table + "[[0.02, 0.0], [0.03, 0.9]]"}).find("charge.ball_size_table[1]: fraction 0.9") != std::string::npos);
    CHECK(refusal({table + "[[0.02, 0.1], [0.03, 1.0]]"}).find("charge.ball_size_table[0]: fraction 0.1") != std::string::npos);
    CHECK(refusal({table + "[[0.02, 0.0], [0.025, 0.6], [0.03, 0.5], [0.031, 1.0]]"}).find("is below the point before's") != std::string::npos);
    CHECK(refusal({table + "[[0.02, 0.0]]"}).find("1 point(s)") != std::string::npos);
    CHECK(refusal({table + "[[0.02, 0.0], [0.03]]"}).find("not a pair of numbers") != std::string::npos);
    CHECK(refusal({table + "[[0.02, 0.0], [0.3, 1.0]]"}).find("too large for a mill") != std::string::npos);
    // Two ways of giving the ball sizes in one file.
    std::string both;
    try {
      load_scene_text("include = \"" MILLSIM_SCENES_DIR "/lab/lab_mill.toml\"\n[charge]\nball_classes = [{diameter_m = 0.025, mass_fraction = 1.0}]\n"
                      "ball_size_table = [[0.02, 0.0], [0.03, 1.0]]\n",
                      "both.toml");
    } catch (const InputError& e) {
      both = e.what();
    }
    CHECK(both.find("charge.ball_size_table: given together with ball_classes") != std::string::npos);
    const std::string rr = "charge.coal.rosin_rammler=";
    CHECK(refusal({"charge.coal.fill_pct=5", rr + "{d63_m = 0.008, n = 0.1, diameter_min_m = 0.005, diameter_max_m = 0.012}"})
              .find("charge.coal.rosin_rammler.n: 0.1; allowed: 0.3 <= n <= 10") != std::string::npos);
    CHECK(refusal({"charge.coal.fill_pct=5", rr + "{d63_m = 0.008, n = 2, diameter_min_m = 0.012, diameter_max_m = 0.005}"})
              .find("charge.coal.rosin_rammler.diameter_max_m") != std::string::npos);
    CHECK(refusal({"charge.coal.fill_pct=5", rr + "{d63_m = 0.008, n = 2}"}).find("needs d63_m, n, diameter_min_m and diameter_max_m") != std::string::npos);
    CHECK(refusal({"charge.coal.fill_pct=5", rr + "{d63_m = 0.008, n = 2, diameter_min_m = 0.005, diameter_max_m = 0.012, spread = 3}"})
              .find("unknown key") != std::string::npos);
  }

  TEST_CASE("size distributions: a --set of one coal radius replaces a scene's table, and the resolved scene loads back the same") {
    const Scene a = lab_distributed();
    CHECK(!a.coal.sizes().empty());
    const Scene one = lab_distributed({"charge.coal.radius_m=0.006"});
    CHECK(one.coal.sizes().empty());
    CHECK(one.coal.radius_m == 0.006);
    const Scene back = load_scene_text(resolved_scene_keys(a), "resolved.toml");
    CHECK(back.balls.size_table.size() == a.balls.size_table.size());
    CHECK(back.coal.rosin_rammler.d63_m == a.coal.rosin_rammler.d63_m);
    CHECK(back.coal.rosin_rammler.classes == 4);
  }

  TEST_CASE("size distributions end to end: a DEM run writes psd.csv, its summary the d50s, its frames the sizes") {
    const std::string dir = (fs::temp_directory_path() / "millsim_psd_run").string();
    fs::remove_all(dir);
    const std::string args = "run " + test::kLabScene +
                             " --set 'charge.ball_size_table=[[0.02, 0.0], [0.025, 0.5], [0.03, 1.0]]' --set charge.coal.fill_pct=10"
                             " --set 'charge.coal.rosin_rammler={d63_m = 0.008, n = 2.0, diameter_min_m = 0.006, diameter_max_m = 0.012}'"
                             " --set outputs.frames_every_s=0.05" +
                             test::short_dem_run_args("0.02") + " --out " + dir;
    const auto r = test::run(args);
    REQUIRE_MESSAGE(r.status == 0, r.output);
    CHECK(fs::exists(dir + "/psd.csv"));
    const std::string summary = test::slurp(dir + "/summary.json");
    CHECK(summary.find("\"ball_d50_m\"") != std::string::npos);
    CHECK(summary.find("\"coal_d50_m\"") != std::string::npos);
    fs::remove_all(dir);
  }
}
