// write_calibration_report (report/calibration_report.h) on hand-made runs whose readings lie on lines
// worked by hand (theta_B = 340 - 2 fill deg, power = 500 + 4 fill kW; the peaks missing): the verdict
// lines (slopes with their errors, the lines that cannot be drawn, a held-out fill estimated back, a
// variant's fill errors), calibration.csv, holdout.csv, robustness.csv, report.md, and calibration.json
// read back by CalibrationFile (report/fill_estimate_report.h). Run with no gnuplot on PATH: no figures.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_helpers.h"
#include "report/calibration_report.h"
#include "report/fill_estimate_report.h"
#include "report/report_helpers.h"

using namespace millsim;
using millsim::test::lines_of;

namespace {

/// PATH emptied for the scope: gnuplot_available() is false, the report is written without figures.
class NoGnuplot {
 public:
  NoGnuplot() : saved_(std::getenv("PATH") ? std::getenv("PATH") : "") { ::setenv("PATH", "", 1); }
  ~NoGnuplot() { ::setenv("PATH", saved_.c_str(), 1); }
  NoGnuplot(const NoGnuplot&) = delete;
  NoGnuplot& operator=(const NoGnuplot&) = delete;

 private:
  std::string saved_;
};

CalibrationRun run_at(const std::string& variant, double fill, bool holdout, double theta, double power_kW) {
  CalibrationRun r;
  r.variant = variant;
  r.fill_pct = fill;
  r.holdout = holdout;
  r.theory_theta_deg = 331;
  r.summary.put_number("theta_B_median_deg", theta, 1.0);
  r.summary.put_number("power_kW_full_mill", power_kW, 2.0);
  r.run_dir = "runs/" + variant + "_" + std::to_string(int(fill));
  return r;
}

/// Baseline fills 0, 10, 20 % on the lines; a held-out 5 %; the variant 1.5 % low (theta, 3 deg up) and 1.5 %
/// high (power, 6 kW up) at 0 and 10 % and without a run at 20 % (the baseline's stands in).
std::vector<CalibrationRun> runs() {
  return {run_at("baseline", 10, false, 320, 540), run_at("baseline", 0, false, 340, 500),  run_at("baseline", 20, false, 300, 580),
          run_at("baseline", 5, true, 330, 520),   run_at("ball_load_30t", 0, false, 343, 506), run_at("ball_load_30t", 10, false, 323, 546)};
}

}  // namespace

TEST_CASE("calibration report: verdict, tables and calibration.json from hand-made runs" * doctest::test_suite("report")) {
  const std::string dir = millsim::test::temp_dir("calibration_report");
  std::filesystem::create_directories(dir);
  const std::vector<CalibrationVariant> variants = {{"baseline", "the scene", {}}, {"ball_load_30t", "30 t of balls", {"charge.ball_load_kg=30000"}}};
  CalibrationSettings st;
  st.scene = "paper";
  st.engine = "dem";
  st.coal_radius_m = 0.008;
  st.jobs = 2;
  st.wall_s = 120;
  std::vector<std::string> verdict;
  {
    NoGnuplot no_gnuplot;
    verdict = write_calibration_report(dir, runs(), variants, st);
  }
  // Three equally weighted points at x = 0, 10, 20 (Sxx = 200): var_b = se^2 / 200, var_a = se^2 500 / 600,
  // cov_ab = -se^2 10 / 200. One run resolves 1.96 se / |b| = 0.98 % of fill for both.
  // Held-out 5 %: sd = sqrt(se^2 + var_a + 25 var_b + 10 cov_ab) / |b| = sqrt(1.4583) / 2 = 0.604 %.
  const std::string none = ": no calibration line (fewer than two fill levels with a value and a standard error; peaks need >= 3 blocks of 0.5 s)";
  const std::vector<std::string> expected = {
      "theta_B: -2.000 +- 0.071 deg per % fill, resolved at 2 se; one run reads the fill to +-1.0 % (95 %)",
      "charge_peak" + none,
      "shell_peak" + none,
      "sensor_peak" + none,
      "vibration_peak" + none,
      "vibration4_peak" + none,
      "power: 4.000 +- 0.141 kW per % fill, resolved at 2 se; one run reads the fill to +-1.0 % (95 %)",
      "held-out 5 %, theta_B: estimated 5.0 % [3.8, 6.2]",
      "held-out 5 %, charge_peak: estimated n/a % [n/a, n/a] (no estimate: no calibration line)",
      "held-out 5 %, shell_peak: estimated n/a % [n/a, n/a] (no estimate: no calibration line)",
      "held-out 5 %, sensor_peak: estimated n/a % [n/a, n/a] (no estimate: no calibration line)",
      "held-out 5 %, vibration_peak: estimated n/a % [n/a, n/a] (no estimate: no calibration line)",
      "held-out 5 %, vibration4_peak: estimated n/a % [n/a, n/a] (no estimate: no calibration line)",
      "held-out 5 %, power: estimated 5.0 % [3.8, 6.2]",
      // Fill errors -1.5, -1.5, 0 (theta) and +1.5, +1.5, 0 (power): means -1.0 and 1.0, largest 1.5. The shifts over
      // the two fills the variant ran (not 20 %, where the baseline stands in): theta +3 with se sqrt(2 + 2) / 2 = 1.00
      // (3 > 2 x 1: affected); power +6 with se sqrt(8 + 8) / 2 = 2.00 (affected).
      "ball_load_30t, theta_B: shift 3.00 +- 1.00 deg (affected at 2 se); mean fill error -1.0 %, largest 1.5 %",
      "ball_load_30t, shell_peak: shift n/a +- n/a deg; mean fill error n/a %, largest n/a %",
      "ball_load_30t, vibration_peak: shift n/a +- n/a deg; mean fill error n/a %, largest n/a %",
      "ball_load_30t, vibration4_peak: shift n/a +- n/a deg; mean fill error n/a %, largest n/a %",
      "ball_load_30t, power: shift 6.00 +- 2.00 kW (affected at 2 se); mean fill error 1.0 %, largest 1.5 %"};
  CHECK(verdict == expected);

  const auto cal = lines_of(millsim::test::slurp(dir + "/calibration.csv"));
  REQUIRE(cal.size() == 4);  // the baseline's fitted runs, by fill; not the held-out one
  CHECK(cal[0] ==
        "fill_pct,theta_B_theory_deg,theta_B_deg,theta_B_se_deg,charge_peak_deg,charge_peak_se_deg,shell_peak_deg,shell_peak_se_deg,"
        "sensor_peak_deg,sensor_peak_se_deg,vibration_peak_deg,vibration_peak_se_deg,vibration4_peak_deg,vibration4_peak_se_deg,power_kW,power_se_kW,flights_landing,shell_impacts,run_dir");
  CHECK(cal[1] == "0,331.000,340.000,1.000,n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a,500.000,2.000,0,0,runs/baseline_0");
  CHECK(cal[3].rfind("20,331.000,300.000,", 0) == 0);

  const auto held = lines_of(millsim::test::slurp(dir + "/holdout.csv"));
  REQUIRE(held.size() == 8);
  CHECK(held[1] == "5,theta_B,deg,330.000,1.000,5.00,0.60,3.82,6.18,1");
  CHECK(held[7] == "5,power,kW,520.000,2.000,5.00,0.60,3.82,6.18,1");
  // A reading without a calibration line has no estimate: its within_interval is n/a, not 0.
  CHECK(held[2].rfind("5,charge_peak,", 0) == 0);
  CHECK(held[2].substr(held[2].size() - 4) == ",n/a");

  const auto rob = lines_of(millsim::test::slurp(dir + "/robustness.csv"));
  REQUIRE(rob.size() == 1 + 3 * 7);  // every baseline fill x every reading
  // Estimate -1.5 % with sd sqrt(se^2 + var_a + 2.25 var_b + 2 (-1.5) cov_ab) / 2 = sqrt(1.99458) / 2 = 0.706 %.
  CHECK(rob[1] == "ball_load_30t,0,theta_B,deg,343.000,1.000,340.000,1.000,3.000,-1.50,-1.50,-2.88,-0.12");
  CHECK(rob[15].rfind("ball_load_30t,20,theta_B,deg,300.000,1.000,300.000,1.000,0.000,20.00,0.00,", 0) == 0);

  const std::string md = millsim::test::slurp(dir + "/report.md");
  CHECK(md.rfind("# Fill-level calibration: paper\n\nEngine dem, coal r = 0.008 m, 6 runs, 2 in parallel, 120 s wall.", 0) == 0);
  CHECK(md.find("| 10 | 331.0 | 320.0 ± 1.0 | n/a ± n/a | n/a ± n/a | n/a ± n/a | n/a ± n/a | n/a ± n/a | 540 ± 2 |\n") != std::string::npos);
  CHECK(md.find("- `ball_load_30t`: 30 t of balls\n") != std::string::npos);
  CHECK(!std::filesystem::exists(dir + "/calibration.png"));

  // calibration.json as millsim estimate reads it: at 320 deg, fill 10 %, sd = sqrt(var_a + 100 var_b + 20
  // cov_ab) / 2 = sqrt(1/3) / 2 = 0.289 %.
  const CalibrationFile c(dir);
  CHECK(millsim::test::printed_by([&](std::ostream& os) { c.print_heading(os); }) == "calibration: paper (dem), fills 0 10 20 %\n");
  CHECK(c.estimate_line("theta_B", 320, 0.0) == "theta_B = 320.00 deg (se 0.00): fill 10.0 %, 95 % interval [9.4, 10.6] %");
  CHECK(c.estimate_line("power", 540, std::nullopt) == "power = 540.00 kW (se 2.00): fill 10.0 %, 95 % interval [8.9, 11.1] %");
  std::filesystem::remove_all(dir);
}
