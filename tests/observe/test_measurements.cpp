// The measurement contract: the catalogue, publishing and reading back through summary.json, the legacy
// layout, refusals of mistyped entries, and the statistics the errors come from.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <set>
#include <stdexcept>

#include "cli_helpers.h"
#include "observe/flights_csv.h"
#include "observe/measurements.h"
#include "util/error.h"
#include "util/stats.h"

using namespace millsim;

TEST_SUITE("tracker") {
  TEST_CASE("measurement catalogue: unique names, a unit for every numeric entry") {
    std::set<std::string> seen;
    for (const auto& s : measurement_catalogue()) {
      INFO(s.name);
      CHECK(seen.insert(s.name).second);
      CHECK(std::string(s.meaning).size() > 5);
      if (s.kind == MeasureKind::Number || s.kind == MeasureKind::Pair || s.kind == MeasureKind::Count) CHECK(std::string(s.unit).size() > 0);
    }
    CHECK(find_measurement("theta_B_median_deg")->kind == MeasureKind::Number);
    CHECK(std::string(find_measurement("theta_B_median_deg")->unit) == "deg");
    CHECK(find_measurement("no_such_thing") == nullptr);
    CHECK(measurement_catalogue_markdown().find("| `power_W_per_m` | number | W/m |") != std::string::npos);
  }

  TEST_CASE("docs/summary.md lists the catalogue as it is in the code") {
    const std::string doc = millsim::test::slurp(MILLSIM_SCENES_DIR "/../docs/summary.md");
    REQUIRE(!doc.empty());
    bool found = false;
    const std::string block = millsim::test::marked_block(doc, "summary-catalogue", &found);
    REQUIRE(found);
    INFO("regenerate with: millsim keys --summary, pasted between the summary-catalogue markers of docs/summary.md");
    CHECK(block == measurement_catalogue_markdown());
  }

  TEST_CASE("measurements round-trip through summary.json with units, errors and sample counts") {
    Measurements m;
    m.put_text("scene", "lab");
    m.put_count("flights", 42);
    m.put_number("theta_B_median_deg", 311.5, 1.25, 40);
    m.put_number("shoulder_deg", NAN);
    m.put_pair("D_median_m", 0.5, -1.2);
    m.put_flag("partial", true);
    m.put_counts("health", {{"nan", 0}, {"escaped", 2}});
    const nlohmann::json j = m.to_json();
    CHECK(j["summary_format"] == 2);
    CHECK(j["theta_B_median_deg"] == 311.5);
    CHECK(j["shoulder_deg"].is_null());
    CHECK(j["measurements"]["theta_B_median_deg"]["unit"] == "deg");
    CHECK(j["measurements"]["theta_B_median_deg"]["se"] == 1.25);
    CHECK(j["measurements"]["theta_B_median_deg"]["samples"] == 40);
    CHECK_FALSE(j["measurements"]["shoulder_deg"].contains("se"));
    const Measurements r = Measurements::from_json(j, "x/summary.json");
    CHECK(r.text("scene") == "lab");
    CHECK(r.count("flights") == 42);
    CHECK(r.number("flights") == 42.0);
    CHECK(r.number("theta_B_median_deg") == 311.5);
    CHECK(r.se("theta_B_median_deg") == 1.25);
    CHECK(r.samples("theta_B_median_deg") == 40);
    CHECK(std::isnan(r.number("shoulder_deg")));
    CHECK(std::isnan(r.se("shoulder_deg")));
    CHECK(r.pair("D_median_m", 1) == -1.2);
    CHECK(r.flag("partial"));
    CHECK(r.counts("health").at("escaped") == 2);
    CHECK_FALSE(r.has("toe_deg"));
    CHECK(std::isnan(r.number("toe_deg")));
    CHECK(r.to_json() == j);
  }

  TEST_CASE("a name outside the catalogue or of another kind is a programming error; a mistyped file is bad input") {
    Measurements m;
    CHECK_THROWS_AS(m.put_number("theta_B_medain_deg", 1.0), std::logic_error);
    CHECK_THROWS_AS(m.put_number("flights", 1.0), std::logic_error);
    CHECK_THROWS_AS(m.text("theta_B_median_deg"), std::logic_error);
    try {
      Measurements::from_json({{"theta_B_median_deg", "west"}}, "runs/a/summary.json");
      FAIL("accepted a string angle");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find("runs/a/summary.json: theta_B_median_deg: wrong type: got a string") != std::string::npos);
    }
    CHECK_THROWS_AS(Measurements::from_json({{"flights", 2.5}}, "s.json"), InputError);
    CHECK_THROWS_AS(Measurements::from_json({{"D_median_m", {1.0}}}, "s.json"), InputError);
    CHECK_THROWS_AS(Measurements::from_json(nlohmann::json::array(), "s.json"), InputError);
    // Names a newer millsim may write are ignored.
    CHECK_FALSE(Measurements::from_json({{"some_future_key", 1}}, "s.json").has("flights"));
  }

  TEST_CASE("the median's standard error: 1.2533 sigma / sqrt(n) from the IQR, checked by sampling") {
    CHECK(kMedianSePerIqr == doctest::Approx(0.92908).epsilon(1e-5));
    std::mt19937 rng(3);
    std::normal_distribution<double> g(10.0, 2.0);
    const int n = 101, trials = 4000;
    double sum = 0, sum2 = 0, se_sum = 0;
    for (int t = 0; t < trials; ++t) {
      std::vector<double> v(n);
      for (auto& x : v) x = g(rng);
      const double med = median(v);
      sum += med, sum2 += med * med, se_sum += median_se(iqr(v), n);
    }
    const double sd = std::sqrt(sum2 / trials - (sum / trials) * (sum / trials));
    CHECK(se_sum / trials == doctest::Approx(sd).epsilon(0.06));
    CHECK(std::isnan(median_se(1.0, 0)));
    CHECK(block_mean_se({1.0, 3.0}) == doctest::Approx(1.0));
    CHECK(std::isnan(block_mean_se({1.0})));
    CHECK(line_slope({0, 1, 2}, {1, 3, 5}) == doctest::Approx(2.0));
  }

  TEST_CASE("flights.csv is written and read back by column name; a malformed row names file, line and column") {
    const std::string path = "/tmp/millsim_test_flights.csv";
    Flight a;
    a.particle = 7, a.radius_m = 0.03, a.t_detach_s = 1.25, a.detach_m = {0, -1.2, 0.4}, a.detach_v_m_s = {0, 1.5, 2.5};
    a.detach_theta_deg = 120.5, a.theta_B_deg = 301.25, a.lands_below_axis = true, a.first_contact_wall = true;
    Flight b = a;
    b.theta_B_deg = 359.997;  // rounds to 360.00: written wrapped, as 0.00
    write_flights_csv(path, {a, b}, [](const Flight& f) { return f.t_detach_s > 1.0; });
    const auto rows = read_flights_csv(path);
    REQUIRE(rows.size() == 2);
    CHECK(rows[1].flight.theta_B_deg == 0.0);
    CHECK(millsim::test::slurp(path).find(",360.00,") == std::string::npos);
    CHECK(rows[0].flight.particle == 7);
    CHECK(rows[0].flight.detach_m.y() == doctest::Approx(-1.2));
    CHECK(rows[0].flight.detach_v_m_s.z() == doctest::Approx(2.5));
    CHECK(rows[0].flight.theta_B_deg == doctest::Approx(301.25));
    CHECK(rows[0].flight.first_contact_wall);
    CHECK(rows[0].in_window);
    {
      std::ofstream f(path);
      f << kFlightsCsvHeader << "\n"
        << "7,0.03,x,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,wall,0,0,0,0,1,1\n";
    }
    try {
      read_flights_csv(path);
      FAIL("accepted a bad row");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find(path + ":2: t_G_s: 'x' is not a number") != std::string::npos);
    }
    {
      std::ofstream f(path);
      f << "particle,radius_m\n7,0.03\n";
    }
    CHECK_THROWS_AS(read_flights_csv(path), InputError);
    std::remove(path.c_str());
  }
}
