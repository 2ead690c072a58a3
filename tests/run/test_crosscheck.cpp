// Crosscheck table: each rule judges what it says, with its noise where the runs state it (pass, fail, not
// resolved), missing values fail, the CSV has a unit per metric and numeric tolerances; the command runs
// both engines again for longer while a metric is not resolved (--extend-until-resolved).
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "run/crosscheck.h"
#include "run/crosscheck_sweep.h"
#include "util/error.h"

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
/// The summary with theta_B and power published with standard errors (deg, W/m).
Measurements noisy(double power, double power_se, double theta_B, double theta_B_se) {
  Measurements m = summary(power, 0.001, 100, theta_B, 1);
  m.put_number("power_W_per_m", power, power_se, 20);
  m.put_number("theta_B_median_deg", theta_B, theta_B_se, 300);
  return m;
}
/// The CSV line of a metric.
std::string csv_line(const std::string& csv, const std::string& metric) {
  const auto at = csv.find("\n" + metric + ",");
  return at == std::string::npos ? "" : csv.substr(at + 1, csv.find('\n', at + 1) - at - 1);
}
}  // namespace

TEST_SUITE("crosscheck") {
  TEST_CASE("the CSV: a unit for every metric, tolerances as numbers with their unit, pass as 1/0, the verdict; every required metric has a row") {
    const auto rows = compare_summaries(summary(1000, 0.001, 100, 330, 10), summary(1000, 0.001, 100, 330, 20));
    const std::string csv = crosscheck_csv(rows);
    CHECK(csv.substr(0, csv.find('\n')) ==
          "metric,unit,bullet,dem,abs_diff,rel_diff,rule,tolerance,tolerance_unit,pass,verdict,noise,diff_lo,diff_hi,noise_known");
    for (const char* m : {"power_W_per_m", "torque_balance_rel_error", "shoulder_deg", "toe_deg", "com_angle_deg", "detach_theta_median_deg",
                          "theta_B_median_deg", "impact_speed_median_m_s", "wall_s"})
      CHECK(csv.find(std::string("\n") + m + ",") != std::string::npos);
    // These summaries state no standard errors: judged on the difference alone, the noise unknown.
    CHECK(csv_line(csv, "power_W_per_m") == "power_W_per_m,W/m,1000,1000,0,0,relative,0.1,1,1,pass,,,,0");
    CHECK(csv_line(csv, "theta_B_median_deg") == "theta_B_median_deg,deg,330,330,0,0,absolute,3,deg,1,pass,,,,0");
    CHECK(csv_line(csv, "torque_balance_rel_error") == "torque_balance_rel_error,1,0.001,0.001,0,0,each_below,0.02,1,1,pass,,,,");
    CHECK(csv_line(csv, "wall_s") == "wall_s,s,10,20,10,0.666667,info,,,,info,,,,");  // reported, not judged
    CHECK(crosscheck_failures(rows) == 0);
    CHECK(crosscheck_unresolved(rows) == 0);
    CHECK(row(rows, "wall_s").judged.verdict == Verdict::Info);
  }

  TEST_CASE("relative, absolute and each-below rules judge at their tolerance") {
    // power: 10 % of the mean; theta_B: 3 deg; torque balance: each <= 0.02.
    // Without standard errors (as these summaries): the difference alone, as before the noise was counted.
    auto rows = compare_summaries(summary(1000, 0.001, 100, 330, 1), summary(1090, 0.019, 100, 332.9, 1));
    CHECK(row(rows, "power_W_per_m").judged.verdict == Verdict::Pass);
    CHECK(row(rows, "power_W_per_m").rel_diff == doctest::Approx(90.0 / 1045.0));
    CHECK(row(rows, "theta_B_median_deg").judged.verdict == Verdict::Pass);
    CHECK_FALSE(row(rows, "theta_B_median_deg").judged.noise_known());
    CHECK(row(rows, "torque_balance_rel_error").judged.verdict == Verdict::Pass);
    rows = compare_summaries(summary(1000, 0.001, 100, 330, 1), summary(1120, 0.021, 106, 333.1, 1));
    CHECK(row(rows, "power_W_per_m").judged.verdict == Verdict::Fail);
    CHECK(row(rows, "theta_B_median_deg").judged.verdict == Verdict::Fail);
    CHECK(row(rows, "torque_balance_rel_error").judged.verdict == Verdict::Fail);
    CHECK(row(rows, "shoulder_deg").judged.verdict == Verdict::Fail);
    CHECK(crosscheck_failures(rows) == 4);
  }

  TEST_CASE("a metric an engine did not produce (no flights: null) is 'missing' and counts as a failure") {
    auto dem = summary_json(1000, 0.001, 100, 330, 1);
    dem["theta_B_median_deg"] = nullptr;
    const auto rows = compare_summaries(summary(1000, 0.001, 100, 330, 1), Measurements::from_json(dem, "test summary"));
    CHECK(row(rows, "theta_B_median_deg").judged.verdict == Verdict::Missing);
    const std::string csv = crosscheck_csv(rows);
    CHECK(csv_line(csv, "theta_B_median_deg").find(",absolute,3,deg,0,missing,") != std::string::npos);  // missing: failed
    CHECK(std::isnan(row(rows, "theta_B_median_deg").dem));
    CHECK(crosscheck_failures(rows) == 1);
  }

  TEST_CASE("with standard errors: pass when the difference's 95 % interval is inside the tolerance, fail beyond it, not resolved across it") {
    // theta_B (3 deg): 1 deg apart with standard errors 0.3 deg each: [0.17, 1.83] inside.
    auto rows = compare_summaries(noisy(1000, 2, 330, 0.3), noisy(1000, 2, 331, 0.3));
    const CrosscheckRow& in = row(rows, "theta_B_median_deg");
    CHECK(in.noise == doctest::Approx(std::sqrt(0.3 * 0.3 + 0.3 * 0.3)));  // the standard error of the difference
    CHECK(in.judged.verdict == Verdict::Pass);
    CHECK(in.judged.hi == doctest::Approx(1 + 1.96 * in.noise));
    CHECK(csv_line(crosscheck_csv(rows), "theta_B_median_deg").find(",absolute,3,deg,1,pass,0.424264,0.168442,1.83156,1") != std::string::npos);
    // 2 deg apart with standard errors 1 deg each: within 3 deg, but [0, 4.77] reaches beyond it.
    rows = compare_summaries(noisy(1000, 2, 330, 1), noisy(1000, 2, 332, 1));
    CHECK(row(rows, "theta_B_median_deg").judged.verdict == Verdict::NotResolved);
    CHECK(crosscheck_unresolved(rows) == 1);
    CHECK(crosscheck_failures(rows) == 0);
    CHECK(csv_line(crosscheck_csv(rows), "theta_B_median_deg").find(",absolute,3,deg,0,not_resolved,") != std::string::npos);  // pass 0
    // 6 deg apart with standard errors 0.5 deg each: [4.61, 7.39], beyond 3 deg.
    rows = compare_summaries(noisy(1000, 2, 330, 0.5), noisy(1000, 2, 336, 0.5));
    CHECK(row(rows, "theta_B_median_deg").judged.verdict == Verdict::Fail);
    CHECK(crosscheck_failures(rows) == 1);
    // The paper scene's quoted theta_B: 311.6 against 306.4 deg, standard errors 1.9 and 1.8 deg: not resolved (it read "NO").
    rows = compare_summaries(noisy(1000, 2, 311.6, 1.9), noisy(1000, 2, 306.4, 1.8));
    CHECK(row(rows, "theta_B_median_deg").judged.verdict == Verdict::NotResolved);
    // Metrics without a standard error keep the old rule and say so.
    CHECK(row(rows, "shoulder_deg").judged.verdict == Verdict::Pass);
    CHECK_FALSE(row(rows, "shoulder_deg").judged.noise_known());
    CHECK(csv_line(crosscheck_csv(rows), "shoulder_deg").find(",pass,,,,0") != std::string::npos);
    CHECK(crosscheck_table(rows).find("noise unknown") != std::string::npos);
  }

  TEST_CASE("a relative rule judges its standard error on the relative scale: divided by |mean| as the difference is") {
    // Power 1000 against 1090 W/m: 8.6 % of the mean 1045 W/m, within 10 %.
    auto rows = compare_summaries(noisy(1000, 2, 330, 0.3), noisy(1090, 2, 330, 0.3));
    const CrosscheckRow& quiet = row(rows, "power_W_per_m");
    CHECK(quiet.noise == doctest::Approx(std::sqrt(8.0)));  // W/m
    CHECK(quiet.judged.se == doctest::Approx(std::sqrt(8.0) / 1045.0));
    CHECK(quiet.judged.hi == doctest::Approx(90.0 / 1045.0 + 1.96 * std::sqrt(8.0) / 1045.0));
    CHECK(quiet.judged.verdict == Verdict::Pass);
    // Standard errors of 10 W/m each: the interval [0.060, 0.113] of the mean reaches beyond 10 %.
    rows = compare_summaries(noisy(1000, 10, 330, 0.3), noisy(1090, 10, 330, 0.3));
    CHECK(row(rows, "power_W_per_m").judged.verdict == Verdict::NotResolved);
    CHECK(row(rows, "power_W_per_m").judged.lo == doctest::Approx((90.0 - 1.96 * std::sqrt(200.0)) / 1045.0));
  }

  TEST_CASE("extended_duration_s: the window the widest not-resolved interval needs, at least twice the window, at most the cap") {
    // theta_B 2 deg apart, standard error of the difference 1.414 deg: the half-width 2.77 must fall to 1,
    // (2.77)^2 = 7.68 times the window.
    const auto rows = compare_summaries(noisy(1000, 2, 330, 1), noisy(1000, 2, 332, 1));
    const double f = std::pow(1.96 * std::sqrt(2.0) / 1.0, 2);
    CHECK(extended_duration_s(rows, 1, 5, 100) == doctest::Approx(1 + 4 * f));
    CHECK(extended_duration_s(rows, 1, 5, 20) == 20);
    // theta_B 1 deg apart, standard error 1.131 deg: needs 1.23 times the window; at least twice is run.
    const auto near = compare_summaries(noisy(1000, 2, 330, 0.8), noisy(1000, 2, 331, 0.8));
    REQUIRE(row(near, "theta_B_median_deg").judged.verdict == Verdict::NotResolved);
    CHECK(extended_duration_s(near, 1, 5, 100) == doctest::Approx(9));
  }
}

namespace {
/// run_crosscheck with what it prints on stdout caught in `said` (doctest's own reports still go out).
int quiet_crosscheck(const CrosscheckRequest& q, const RunLauncher& launch, std::string& said) {
  std::ostringstream text;
  std::streambuf* old = std::cout.rdbuf(text.rdbuf());
  struct Restore {
    std::streambuf* old;
    ~Restore() { std::cout.rdbuf(old); }
  } restore{old};
  const int status = run_crosscheck(q, launch);
  said = text.str();
  return status;
}

/// A stand-in for both engines: theta_B `gap` deg apart, each with a standard error that falls as
/// se_per_s / (statistics window in s), the others alike; records every run's run.duration_s.
RunLauncher fake_engines(std::vector<double>& durations, double gap, double se_per_s) {
  return [&durations, gap, se_per_s](const SweepRun& r) {
    durations.push_back(r.scene.run.duration_s);
    const double window = r.scene.run.duration_s - r.scene.run.startup_s;
    LaunchResult out;
    out.status = 0;
    out.summary = noisy(1000, 2, r.name == "bullet" ? 330 : 330 + gap, se_per_s / window);
    return out;
  };
}

CrosscheckRequest lab_crosscheck(const std::string& dir) {
  CrosscheckRequest q;
  q.scene_path = MILLSIM_SCENES_DIR "/lab/lab_mill.toml";  // run.startup_s 0.5 s, run.duration_s 2 s
  q.dir = dir;
  q.sweep.quiet = true;
  return q;
}
}  // namespace

TEST_CASE("crosscheck: exit 4 when none fails but one is not resolved; --extend-until-resolved runs both again, longer, until resolved" *
          doctest::test_suite("crosscheck")) {
  namespace fs = std::filesystem;
  const std::string dir = (fs::temp_directory_path() / "millsim_test_crosscheck_extend").string();
  fs::remove_all(dir);
  // theta_B 1.5 deg apart, standard error of each run 1.5 / 1.5 deg after the lab's 1.5 s window: the
  // difference's [0, 4.27] straddles 3 deg.
  std::vector<double> d;
  CrosscheckRequest q = lab_crosscheck(dir);
  std::string said;
  CHECK(quiet_crosscheck(q, fake_engines(d, 1.5, 1.5), said) == kExitNotResolved);
  CHECK(said.find("0 metric(s) outside tolerance, 1 not resolved") != std::string::npos);
  CHECK(d == std::vector<double>{2, 2});
  std::ifstream csv(dir + "/crosscheck.csv");
  std::stringstream all;
  all << csv.rdbuf();
  CHECK(all.str().find("\ntheta_B_median_deg,deg,330,331.5,1.5,") != std::string::npos);
  CHECK(all.str().find(",not_resolved,") != std::string::npos);

  // Extended: the window (1.96 x 1.414 / 1.5)^2 = 3.41 times longer, to 5.62 s, where the interval (its
  // noise fell faster than the estimate assumed) is inside 3 deg.
  d.clear();
  q.extend = true;
  q.max_duration_s = 20;
  CHECK(quiet_crosscheck(q, fake_engines(d, 1.5, 1.5), said) == 0);
  CHECK(said.find("crosscheck: not resolved at run.duration_s = 2 s: theta_B_median_deg; both engines again to 5.62") != std::string::npos);
  REQUIRE(d.size() == 4);
  CHECK(d[2] == doctest::Approx(0.5 + 1.5 * std::pow(1.96 * std::sqrt(2.0) / 1.5, 2)));
  CHECK(d[3] == d[2]);

  // On the tolerance (3 deg apart) no length resolves it: straight to the cap (4 x 2 s by default), then
  // reported not resolved at the cap.
  d.clear();
  q.max_duration_s = 0;
  CHECK(quiet_crosscheck(q, fake_engines(d, 3.0, 1.5), said) == kExitNotResolved);
  CHECK(said.find("1 not resolved (at the cap, run.duration_s = 8 s)") != std::string::npos);
  CHECK(d == std::vector<double>{2, 2, 8, 8});

  // A resolved failure is exit 3 (the extension is not needed for it).
  d.clear();
  q.extend = false;
  CHECK(quiet_crosscheck(q, fake_engines(d, 10.0, 0.5), said) == kExitRun);
  CHECK(d.size() == 2);
  // A cap without the extension, or shorter than the scene's run, is refused before anything runs.
  q.max_duration_s = 8;
  CHECK_THROWS_AS(quiet_crosscheck(q, fake_engines(d, 1.5, 1.5), said), InputError);
  q.extend = true;
  q.max_duration_s = 1;
  CHECK_THROWS_AS(quiet_crosscheck(q, fake_engines(d, 1.5, 1.5), said), InputError);
  CHECK(d.size() == 2);
  fs::remove_all(dir);
}
