// Crosscheck table: each rule judges what it says, missing values fail, the CSV has a unit per metric and numeric tolerances.
#include <doctest/doctest.h>

#include <cmath>

#include "run/crosscheck.h"

using namespace millsim;

namespace {
nlohmann::json summary_json(double power, double balance, double shoulder, double theta_B, double wall) {
  return {{"power_W_per_m", power},
          {"torque_balance_rel_error", balance},
          {"shoulder_deg", shoulder},
          {"toe_deg", 340.0},
          {"com_angle_deg", 50.0},
          {"detach_theta_median_deg", 140.0},
          {"theta_B_median_deg", theta_B},
          {"impact_speed_median_m_s", 4.0},
          {"cataracting_ball_fraction", 0.1},
          {"wall_s", wall}};
}
Measurements summary(double power, double balance, double shoulder, double theta_B, double wall) {
  return Measurements::from_json(summary_json(power, balance, shoulder, theta_B, wall), "test summary");
}
const CrosscheckRow& row(const std::vector<CrosscheckRow>& rows, const std::string& m) {
  for (const auto& r : rows)
    if (r.metric == m) return r;
  FAIL("no row " << m);
  return rows.front();
}
}  // namespace

TEST_SUITE("crosscheck") {
  TEST_CASE("the CSV: a unit for every metric, tolerances as numbers with their unit, pass as 1/0; every required metric has a row") {
    const auto rows = compare_summaries(summary(1000, 0.001, 100, 330, 10), summary(1000, 0.001, 100, 330, 20));
    const std::string csv = crosscheck_csv(rows);
    CHECK(csv.rfind("metric,unit,bullet,dem,abs_diff,rel_diff,rule,tolerance,tolerance_unit,pass\n", 0) == 0);
    for (const char* m : {"power_W_per_m", "torque_balance_rel_error", "shoulder_deg", "toe_deg", "com_angle_deg", "detach_theta_median_deg",
                          "theta_B_median_deg", "impact_speed_median_m_s", "wall_s"})
      CHECK(csv.find(std::string("\n") + m + ",") != std::string::npos);
    CHECK(csv.find("\npower_W_per_m,W/m,1000,1000,0,0,relative,0.1,1,1\n") != std::string::npos);
    CHECK(csv.find("\ntheta_B_median_deg,deg,330,330,0,0,absolute,3,deg,1\n") != std::string::npos);
    CHECK(csv.find("\ntorque_balance_rel_error,1,0.001,0.001,0,0,each_below,0.02,1,1\n") != std::string::npos);
    CHECK(csv.find(",info,,,\n") != std::string::npos);  // wall_s: reported, not judged
    CHECK(crosscheck_failures(rows) == 0);
    CHECK(row(rows, "wall_s").pass == "info");
  }

  TEST_CASE("relative, absolute and each-below rules judge at their tolerance") {
    // power: 10 % of the mean; theta_B: 3 deg; torque balance: each <= 0.02.
    auto rows = compare_summaries(summary(1000, 0.001, 100, 330, 1), summary(1090, 0.019, 100, 332.9, 1));
    CHECK(row(rows, "power_W_per_m").pass == "yes");
    CHECK(row(rows, "power_W_per_m").rel_diff == doctest::Approx(90.0 / 1045.0));
    CHECK(row(rows, "theta_B_median_deg").pass == "yes");
    CHECK(row(rows, "torque_balance_rel_error").pass == "yes");
    rows = compare_summaries(summary(1000, 0.001, 100, 330, 1), summary(1120, 0.021, 106, 333.1, 1));
    CHECK(row(rows, "power_W_per_m").pass == "NO");
    CHECK(row(rows, "theta_B_median_deg").pass == "NO");
    CHECK(row(rows, "torque_balance_rel_error").pass == "NO");
    CHECK(row(rows, "shoulder_deg").pass == "NO");
    CHECK(crosscheck_failures(rows) == 4);
  }

  TEST_CASE("a metric an engine did not produce (no flights: null) is 'missing' and counts as a failure") {
    auto dem = summary_json(1000, 0.001, 100, 330, 1);
    dem["theta_B_median_deg"] = nullptr;
    const auto rows = compare_summaries(summary(1000, 0.001, 100, 330, 1), Measurements::from_json(dem, "test summary"));
    CHECK(row(rows, "theta_B_median_deg").pass == "missing");
    const std::string csv = crosscheck_csv(rows);
    const auto at = csv.find("\ntheta_B_median_deg,");
    REQUIRE(at != std::string::npos);
    CHECK(csv.substr(at, csv.find('\n', at + 1) - at).find(",absolute,3,deg,0") != std::string::npos);  // missing: failed
    CHECK(std::isnan(row(rows, "theta_B_median_deg").dem));
    CHECK(crosscheck_failures(rows) == 1);
  }
}
