// The fill-level calibration: the weighted line, its inversion with an interval, the readings taken from
// a summary, and `millsim calibrate` / `millsim estimate` end to end on a short lab-mill sweep.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "cli_helpers.h"
#include "run/calibration.h"

using namespace millsim;
using namespace millsim::test;
namespace fs = std::filesystem;

TEST_SUITE("calibration") {
  TEST_CASE("weighted line: exact points give the line and the textbook covariance") {
    const std::vector<double> x = {0, 5, 10, 15}, se = {1, 2, 1, 2};
    std::vector<double> y;
    for (double v : x) y.push_back(335.0 - 0.4 * v);
    const LinearFit f = weighted_line_fit(x, y, se);
    REQUIRE(f.ok);
    CHECK(f.n == 4);
    CHECK(f.a == doctest::Approx(335.0));
    CHECK(f.b == doctest::Approx(-0.4));
    CHECK(f.chi2 == doctest::Approx(0.0).epsilon(1e-12));
    CHECK(f.scale == 1.0);
    // var(b) = S / (S Sxx - Sx^2) with S = sum 1/se^2 = 2.5, Sx = 5/4 + 15/4 + 10 = 15, Sxx = 25/4 + 100 + 225/4 = 162.5.
    CHECK(f.var_b == doctest::Approx(2.5 / (2.5 * 162.5 - 15.0 * 15.0)));
    CHECK(f.var_a == doctest::Approx(162.5 / (2.5 * 162.5 - 15.0 * 15.0)));
    // Points that scatter beyond their errors inflate the covariance by chi^2 / dof.
    std::vector<double> yn = y;
    yn[1] += 6, yn[2] -= 6;
    const LinearFit g = weighted_line_fit(x, yn, se);
    CHECK(g.scale > 1.0);
    CHECK(g.var_b == doctest::Approx(f.var_b * g.scale));
    // Points without a standard error are left out; fewer than two leave no line.
    CHECK(weighted_line_fit({0, 5}, {1, 2}, {1, NAN}).ok == false);
  }

  TEST_CASE("inverting the line: the fill back, and an interval that covers the truth 95 % of the time") {
    const double a = 335.0, b = -0.4, noise = 1.0;  // deg, deg per %, deg
    const std::vector<double> x = {0, 5, 10, 15}, se(4, noise);
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, noise);
    int covered = 0, trials = 2000;
    for (int t = 0; t < trials; ++t) {
      std::vector<double> y;
      for (double v : x) y.push_back(a + b * v + n(rng));
      const LinearFit f = weighted_line_fit(x, y, se);
      // Hidden fill 7.5 %, measured with the same noise.
      const FillEstimate e = estimate_fill(f, a + b * 7.5 + n(rng), noise);
      REQUIRE(e.ok);
      covered += e.lo_pct <= 7.5 && 7.5 <= e.hi_pct;
    }
    CHECK(double(covered) / trials == doctest::Approx(0.95).epsilon(0.03));
    // A noiseless line: the estimate is exact and its spread is the reading's noise over the slope.
    const LinearFit exact = weighted_line_fit(x, {a, a + 5 * b, a + 10 * b, a + 15 * b}, {1e-9, 1e-9, 1e-9, 1e-9});
    const FillEstimate e = estimate_fill(exact, a + b * 12.0, 0.8);
    CHECK(e.fill_pct == doctest::Approx(12.0));
    CHECK(e.sd_pct == doctest::Approx(0.8 / 0.4));
    CHECK(e.resolved);
    CHECK_FALSE(estimate_fill(LinearFit{}, 330.0, 1.0).ok);
  }

  TEST_CASE("readings from a summary: angles unwrapped past C, the median's error from the IQR, power's from W/m") {
    nlohmann::json s = {{"theta_B_median_deg", 311.5}, {"theta_B_iqr_deg", 37.2},        {"flights_landing", 166},
                        {"theta_peak_shell_deg", 4.0}, {"theta_peak_shell_se_deg", 2.0}, {"theta_peak_sensor_deg", nullptr},
                        {"power_kW_full_mill", 550.0}, {"power_W_per_m", 91666.7},       {"power_W_per_m_stderr", 1000.0}};
    // A summary of format 1 (no "measurements" section): the errors come from the fields beside the values.
    const Measurements m = Measurements::from_json(s, "test summary");
    const Reading t = read_reading(m, "theta_B");
    CHECK(t.value == 311.5);
    CHECK(t.se == doctest::Approx(kMedianSePerIqr * 37.2 / std::sqrt(166.0)));
    CHECK(m.samples("theta_B_median_deg") == 166);
    CHECK(read_reading(m, "shell_peak").value == 364.0);
    CHECK(std::isnan(read_reading(m, "sensor_peak").value));
    CHECK(std::isnan(read_reading(m, "vibration_peak").value));  // a run without the elastic shell
    CHECK(read_reading(m, "power").se == doctest::Approx(1000.0 * 550.0 / 91666.7));
  }

  TEST_CASE("millsim calibrate and estimate: a two-level lab sweep, and its refusals") {
    const std::string dir = temp_dir("calibrate");
    const std::string scene = std::string(MILLSIM_SCENES_DIR) + "/lab/lab_mill.toml";
    // Bad input: nothing is written.
    Result bad = run("calibrate " + scene + " --fill 0,x --out " + dir);
    CHECK(bad.status == 2);
    CHECK(bad.output.find("--fill: 'x' is not allowed") != std::string::npos);
    CHECK(run("calibrate " + scene + " --fill 5 --out " + dir).status == 2);
    CHECK_FALSE(fs::exists(dir));

    Result r = run("calibrate " + scene + " --fill 0,10 --coal-radius 0.008 --set run.duration_s=2.0 --out " + dir);
    INFO(r.output);
    REQUIRE(r.status == 0);
    for (const char* f :
         {"calibration.csv", "calibration.json", "report.md", "runs/baseline_fill0/shell_impacts.csv", "runs/baseline_fill10/summary.json"})
      CHECK(fs::exists(fs::path(dir) / f));
    std::ifstream cj(fs::path(dir) / "calibration.json");
    const auto cal = nlohmann::json::parse(cj);
    CHECK(cal["fills_pct"].size() == 2);
    CHECK(cal["readings"]["theta_B"]["fit"]["ok"].get<bool>());
    // The line through the two theta_B points gives their fills back.
    const double t10 = cal["readings"]["theta_B"]["points"][1]["value"].get<double>();
    Result e = run("estimate --calibration " + dir + " --theta " + std::to_string(t10) + " --se 0");
    INFO(e.output);
    CHECK(e.status == 0);
    CHECK(e.output.find("fill 10.0 %") != std::string::npos);
    Result er = run("estimate --calibration " + dir + " --run " + dir + "/runs/baseline_fill0");
    CHECK(er.status == 0);
    CHECK(er.output.find("theta_B = ") != std::string::npos);
    CHECK(er.output.find("power = ") != std::string::npos);
    CHECK(run("estimate --calibration " + dir + " --theta 300 --reading nope").status == 2);
    CHECK(run("estimate --calibration " + dir + "/nowhere --theta 300").status == 2);
    CHECK(run("estimate --calibration " + dir).status == 2);
    fs::remove_all(dir);
  }
}
