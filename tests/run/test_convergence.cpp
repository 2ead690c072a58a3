// Convergence analysis: errors against the reference, noise, the Pareto front and the acceptance; and a
// quick real sweep on the lab mill that writes the CSV.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "run/convergence.h"
#include "run/runner.h"
#include "scene/shell_angle.h"
#include "scene/scene_loader.h"
#include "util/stats.h"

using namespace millsim;

namespace {
ConvergenceRun run(const std::string& knob, double value, double wall, double power, double theta_B, bool failed = false) {
  ConvergenceRun r;
  r.setting = {"bullet", knob, value, {}, knob == "default"};
  r.wall_s = wall;
  r.summary = Measurements::from_json({{"power_W_per_m", power},
                                       {"power_W_per_m_stderr", 5.0},
                                       {"shoulder_deg", 120.0},
                                       {"toe_deg", 340.0},
                                       {"detach_theta_median_deg", 140.0},
                                       {"theta_B_median_deg", theta_B},
                                       {"theta_B_iqr_deg", 20.0},
                                       {"detach_theta_iqr_deg", 10.0},
                                       {"impact_speed_median_m_s", 4.0},
                                       {"impact_speed_iqr_m_s", 1.0},
                                       {"flights", 400},
                                       {"failed", failed}},
                                      "test summary");
  return r;
}
double err(const std::vector<ConvergenceError>& e, const std::string& knob, double v, const std::string& m) {
  for (const auto& x : e)
    if (x.knob == knob && x.value == v && x.metric == m) return x.error;
  return NAN;
}
const Equivalence& judged(const std::vector<ConvergenceError>& e, const std::string& knob, double v, const std::string& m) {
  for (const auto& x : e)
    if (x.knob == knob && x.value == v && x.metric == m) return x.judged;
  FAIL("no error " << knob << " " << v << " " << m);
  return e.front().judged;
}
}  // namespace

TEST_SUITE("convergence") {
  TEST_CASE("errors against the reference: power relative, angles absolute; noise from the block and IQR spreads") {
    const std::vector<ConvergenceRun> runs = {run("reference", 1e-4, 100, 1000, 330), run("dt_s", 1e-3, 10, 1030, 334),
                                              run("dt_s", 4e-3, 2, 800, 331, true)};
    const auto e = convergence_errors(runs);
    CHECK(err(e, "reference", 1e-4, "power_W_per_m") == 0);
    CHECK(err(e, "dt_s", 1e-3, "power_W_per_m") == doctest::Approx(0.03));
    CHECK(err(e, "dt_s", 1e-3, "theta_B_median_deg") == doctest::Approx(4.0));
    CHECK(std::isnan(err(e, "dt_s", 4e-3, "power_W_per_m")));  // a failed run has no values
    for (const auto& x : e)
      if (x.knob == "dt_s" && x.value == 1e-3 && x.metric == "theta_B_median_deg")
        CHECK(x.noise == doctest::Approx(std::sqrt(2.0) * kMedianSePerIqr * 20.0 / 20.0));
    // theta_B 4 deg off: outside the 3 deg acceptance, worst/tol = 4/3; but 4 ± 1.96 x 1.31 deg straddles 3 deg:
    // not resolved, so the run does not meet the acceptance (nor fails it).
    CHECK(normalised_error(e, "bullet", "dt_s", 1e-3) == doctest::Approx(4.0 / 3.0));
    CHECK(judged(e, "dt_s", 1e-3, "theta_B_median_deg").verdict == Verdict::NotResolved);
    CHECK(convergence_verdict(e, "bullet", "dt_s", 1e-3) == Verdict::NotResolved);
    CHECK_FALSE(meets_tolerance(e, "bullet", "dt_s", 1e-3));
    // The reference against itself: 0 apart with no sampling error.
    CHECK(judged(e, "reference", 1e-4, "theta_B_median_deg").se == 0);
    CHECK(convergence_verdict(e, "bullet", "reference", 1e-4) == Verdict::Pass);
    CHECK(meets_tolerance(e, "bullet", "reference", 1e-4));
    CHECK(convergence_verdict(e, "bullet", "dt_s", 4e-3) == Verdict::Missing);  // a failed run has no values
    CHECK_FALSE(meets_tolerance(e, "bullet", "dt_s", 4e-3));
  }

  TEST_CASE("the acceptance as an equivalence test: a run passes when every judged metric's 95 % interval is inside it") {
    // Power and theta_B carry standard errors (5 W/m; 0.929 x 20 deg / sqrt(400) = 0.93 deg per run).
    const std::vector<ConvergenceRun> runs = {run("reference", 1e-4, 100, 1000, 330), run("dt_s", 1e-3, 10, 1005, 330.2),
                                              run("dt_s", 2e-3, 5, 1005, 340), run("dt_s", 5e-3, 3, 1050, 330.2)};
    auto e = convergence_errors(runs);
    // 0.5 % and 0.2 deg off: intervals [0, 1.9 %] and [0, 2.8 deg], inside 5 % and 3 deg.
    const Equivalence& t = judged(e, "dt_s", 1e-3, "theta_B_median_deg");
    CHECK(t.se == doctest::Approx(std::sqrt(2.0) * kMedianSePerIqr * 20.0 / 20.0));
    CHECK(t.hi == doctest::Approx(0.2 + 1.96 * t.se));
    CHECK(t.verdict == Verdict::Pass);
    // Power is relative: its noise divided by the reference's value as its error is.
    const Equivalence& p = judged(e, "dt_s", 1e-3, "power_W_per_m");
    CHECK(p.diff == doctest::Approx(0.005));
    CHECK(p.se == doctest::Approx(std::sqrt(50.0) / 1000.0));
    CHECK(p.verdict == Verdict::Pass);
    CHECK(convergence_verdict(e, "bullet", "dt_s", 1e-3) == Verdict::Pass);
    CHECK(meets_tolerance(e, "bullet", "dt_s", 1e-3));
    // theta_B 10 deg off with 1.31 deg of noise: [7.4, 12.6], beyond 3 deg.
    CHECK(judged(e, "dt_s", 2e-3, "theta_B_median_deg").verdict == Verdict::Fail);
    CHECK(convergence_verdict(e, "bullet", "dt_s", 2e-3) == Verdict::Fail);
    // Power 5 % off: [3.6 %, 6.4 %] straddles 5 %.
    CHECK(judged(e, "dt_s", 5e-3, "power_W_per_m").verdict == Verdict::NotResolved);
    CHECK(convergence_verdict(e, "bullet", "dt_s", 5e-3) == Verdict::NotResolved);
    // Shoulder and toe state no standard error: their error alone against 3 deg (the old rule), and the
    // metric not judged (impact speed) has no verdict.
    CHECK_FALSE(judged(e, "dt_s", 1e-3, "shoulder_deg").noise_known());
    CHECK(judged(e, "dt_s", 1e-3, "shoulder_deg").verdict == Verdict::Pass);
    CHECK(judged(e, "dt_s", 1e-3, "impact_speed_median_m_s").verdict == Verdict::Info);
    std::vector<ConvergenceRun> off = runs;
    off[1].summary.put_number("shoulder_deg", 124.0);  // 4 deg from the reference's 120, noise unknown
    e = convergence_errors(off);
    CHECK(judged(e, "dt_s", 1e-3, "shoulder_deg").verdict == Verdict::Fail);
    CHECK(convergence_verdict(e, "bullet", "dt_s", 1e-3) == Verdict::Fail);
  }

  TEST_CASE("--reference-engine: one engine's runs judged against the other engine's reference") {
    std::vector<ConvergenceRun> runs = {run("reference", 1e-4, 100, 1000, 330), run("default", 0, 10, 1030, 334)};
    ConvergenceRun dem_ref = run("reference", 0.0125, 300, 1100, 326);
    dem_ref.setting.engine = "dem";
    runs.push_back(dem_ref);
    const auto own = convergence_errors(runs), cross = convergence_errors(runs, "dem");
    CHECK(err(own, "default", 0, "power_W_per_m") == doctest::Approx(0.03));
    CHECK(err(cross, "default", 0, "power_W_per_m") == doctest::Approx(70.0 / 1100.0));
    CHECK(err(cross, "default", 0, "theta_B_median_deg") == doctest::Approx(8.0));
    CHECK(err(cross, "reference", 1e-4, "theta_B_median_deg") == doctest::Approx(4.0));  // Bullet's own finest run, judged too
  }

  TEST_CASE("Pareto front: a run slower and less accurate than another is off it; failed runs are off it") {
    const std::vector<ConvergenceRun> runs = {run("reference", 1e-4, 100, 1000, 330), run("dt_s", 1e-3, 10, 1010, 331),
                                              run("dt_s", 2e-3, 20, 1040, 333),  // slower and worse than 1e-3: dominated
                                              run("dt_s", 5e-3, 3, 1100, 336), run("dt_s", 8e-3, 1, 900, 330, true)};
    const auto e = convergence_errors(runs);
    const auto front = pareto_front(runs, e, "bullet");
    REQUIRE(front.size() == 2);
    CHECK(runs[front[0]].setting.value == 5e-3);  // sorted by wall time
    CHECK(runs[front[1]].setting.value == 1e-3);
  }

  TEST_CASE("a quick Bullet sweep of the lab mill writes error_vs_runtime.csv with the issue's columns") {
    namespace fs = std::filesystem;
    const Scene base = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {"run.duration_s=1.2", "run.startup_s=0.6"});
    std::vector<ConvergenceRun> runs;
    for (const auto& s : convergence_settings(EngineKind::Bullet, true, base)) {
      if (s.knob != "default" && s.knob != "reference" && s.knob != "dt_s") continue;
      std::vector<std::string> sets = s.sets;
      sets.push_back("run.duration_s=1.2");
      sets.push_back("run.startup_s=0.6");
      const Scene sc = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", sets);
      const RunOutcome out = run_scene(sc, RunOptions{});
      runs.push_back({s, out.summary, out.summary.number("wall_s")});
    }
    const std::string dir = (fs::temp_directory_path() / "millsim_test_convergence").string();
    fs::remove_all(dir);
    fs::create_directories(dir);
    write_convergence_outputs(dir, base.name, runs);
    std::ifstream f(dir + "/error_vs_runtime.csv");
    std::string header;
    std::getline(f, header);
    // The columns, then the units of the mixed-unit ones (docs/outputs.md).
    CHECK(header == "engine,setting,value,wall_s,metric,value_measured,error,value_unit,value_measured_unit,error_unit");
    int rows = 0, ref_zero = 0, units = 0;
    for (std::string line; std::getline(f, line); ++rows) {
      std::vector<std::string> v;
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, ',');) v.push_back(c);
      if (line.size() && line.back() == ',') v.emplace_back();
      REQUIRE(v.size() == 10);
      if (v[1] == "reference" && v[6] == "0") ++ref_zero;
      if (v[1] == "dt_s") CHECK(v[7] == "s");
      if (v[4] == "power_W_per_m") units += v[8] == "W/m" && v[9] == "1";         // relative error
      if (v[4] == "theta_B_median_deg") units += v[8] == "deg" && v[9] == "deg";  // absolute error
    }
    CHECK(rows == int(runs.size() * convergence_metrics().size()));
    CHECK(ref_zero >= 5);  // the reference's own errors are 0 (all metrics it produced)
    CHECK(units == 2 * int(runs.size()));
    CHECK(fs::exists(dir + "/report.md"));
    CHECK(fs::exists(dir + "/runs.csv"));
    // noise.csv and runs.csv carry each judgement's verdict (noise.csv its interval too).
    std::ifstream noise(dir + "/noise.csv"), runs_csv(dir + "/runs.csv");
    std::getline(noise, header);
    CHECK(header == "engine,setting,value,metric,error,noise,within_2_noise,value_unit,error_unit,verdict,error_lo,error_hi,noise_known");
    std::getline(runs_csv, header);
    CHECK(header.size() > 8);
    CHECK(header.substr(header.size() - 8) == ",verdict");
    int verdicts = 0;
    for (std::string line; std::getline(runs_csv, line);) {
      const std::string v = line.substr(line.rfind(',') + 1);
      verdicts += v == "pass" || v == "fail" || v == "not_resolved" || v == "missing";
    }
    CHECK(verdicts == int(runs.size()));
    std::stringstream report;
    report << std::ifstream(dir + "/report.md").rdbuf();
    CHECK(report.str().find("| worst/tol | verdict |") != std::string::npos);
  }
}

TEST_CASE("convergence and crosscheck compare shell angles round the circle" * doctest::test_suite("convergence")) {
  // A toe at 354 deg in the reference and at 2 deg in a run is 8 deg off, not 352.
  auto a = run("reference", 1e-4, 100, 1000, 358), b = run("dt_s", 1e-3, 10, 1000, 1);
  b.summary = Measurements::from_json({{"power_W_per_m", 1000.0}, {"toe_deg", 2.0}, {"theta_B_median_deg", 1.0}, {"failed", false}}, "b");
  a.summary = Measurements::from_json({{"power_W_per_m", 1000.0}, {"toe_deg", 354.0}, {"theta_B_median_deg", 358.0}, {"failed", false}}, "a");
  const auto e = convergence_errors({a, b});
  CHECK(err(e, "dt_s", 1e-3, "toe_deg") == doctest::Approx(8.0));
  CHECK(err(e, "dt_s", 1e-3, "theta_B_median_deg") == doctest::Approx(3.0));
  CHECK(shell_angle_gap_deg(10, 350) == doctest::Approx(20));
  CHECK(shell_angle_gap_deg(90, 270) == doctest::Approx(180));
  CHECK(shell_angle_gap_deg(-5, 5) == doctest::Approx(10));
}
