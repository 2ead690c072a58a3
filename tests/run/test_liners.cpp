// Liner study: the table holds the liners, and the judgement uses the paper's four statements
// about the charge (and nothing about theta), with the stated bounds.
#include <doctest/doctest.h>

#include "engine/drum_geometry.h"

#include <set>

#include "engine/drum_geometry.h"
#include "run/liner_study.h"
#include "scene/scene_loader.h"

using namespace millsim;

namespace {
const std::string kFill0 = MILLSIM_SCENES_DIR "/paper/fill0.toml";
LinerResult result(const std::string& regime, double detach_deg, double power_kW, std::optional<double> ball_c_deg) {
  LinerResult r;
  r.scene = load_scene(kFill0);
  r.summary = Measurements::from_json({{"regime", regime},
                                       {"detach_theta_median_deg", detach_deg},
                                       {"power_kW_full_mill", power_kW},
                                       {"theta_B_median_deg", 10.0}},  // far from the theory: must not matter
                                      "test");
  if (ball_c_deg) {
    r.ball_c = Flight{};
    r.ball_c->detach_theta_deg = *ball_c_deg;
  }
  judge_liner(r);
  return r;
}
}  // namespace

TEST_CASE("liners: the table holds the bare shell at three frictions with and without rolling, shallow bars, the old bars and wave liners" * doctest::test_suite("liners")) {
  const auto v = liner_variants();
  std::set<std::string> names;
  for (const auto& x : v) {
    names.insert(x.name);
    CHECK_NOTHROW(load_scene(kFill0, x.sets));  // every variant is a valid scene
  }
  CHECK(names.size() == v.size());
  for (const char* n : {"bare_mu0.5", "bare_mu0.8", "bare_mu1.0", "bare_mu0.5_roll", "bare_mu0.8_roll", "bare_mu1.0_roll", "bars24_6x8cm"})
    CHECK(names.count(n) == 1);
  int shallow = 0, waves = 0;
  for (const auto& x : v) {
    const Scene s = load_scene(kFill0, x.sets);
    if (s.mill.liner.kind == LinerKind::Bars && s.mill.liner.lifters >= 36 && s.mill.liner.lifter_height_m <= 0.04) ++shallow;
    if (s.mill.liner.kind == LinerKind::Wave) {
      ++waves;
      CHECK(make_drum_geometry(s).mesh);  // a wave liner is a mesh
    }
  }
  CHECK(shallow >= 4);
  CHECK(waves == 3);
}

TEST_CASE("liners: judged by the paper's statements about the charge, with the stated bounds" * doctest::test_suite("liners")) {
  const Scene s = load_scene(kFill0);
  const LinerResult ok = result("cataracting", 0, 0, 0);
  const double th = ok.theory_detach_deg, bond = ok.bond_kW;
  CHECK(th == doctest::Approx(127.2).epsilon(0.01));  // Davis at 77 % of critical speed
  CHECK(bond == doctest::Approx(571).epsilon(0.02));
  const LinerResult good = result("cataracting", th + 4, bond * 1.2, th - 9);
  CHECK(good.meets_all());
  CHECK_FALSE(result("cascading", th, bond, th).meets_all());
  CHECK_FALSE(result("cataracting", th + 6, bond, th).detachment_near);
  CHECK_FALSE(result("cataracting", th, bond * 1.3, th).power_industrial);
  CHECK_FALSE(result("cataracting", th, bond, th + 11).ball_c_rides);
  CHECK_FALSE(result("cataracting", th, bond, std::nullopt).ball_c_rides);  // ball C never flew
  (void)s;
}

#include "report/paper_claims.h"
#include "theory/theory.h"

namespace {
StudyCase study_case(double fill_pct, double detach, double detach_se, double theta_b, double theta_se) {
  StudyCase c;
  c.scene = load_scene(MILLSIM_SCENES_DIR "/paper/fill0.toml");
  c.fill_pct = fill_pct;
  c.theory = theory_at_fill(c.scene, fill_pct / 100, CosAlphaRounding::Exact);
  c.summary.put_text("regime", "cataracting");
  c.summary.put_number("detach_theta_median_deg", detach, detach_se, 100);
  c.summary.put_number("theta_B_median_deg", theta_b, theta_se, 100);
  return c;
}
std::string verdict(const std::vector<PaperClaim>& v, const std::string& claim_start, const std::string& where) {
  for (const auto& c : v)
    if (c.claim.rfind(claim_start, 0) == 0 && c.where == where) return c.verdict;
  return "missing";
}
}  // namespace

TEST_CASE("paper claims: holds, does not hold, or not resolved at two standard errors" * doctest::test_suite("liners")) {
  const double th0 = theory_at_fill(load_scene(MILLSIM_SCENES_DIR "/paper/fill0.toml"), 0, CosAlphaRounding::Exact).detach_theta_deg;
  // Detachment: 4 deg off with SE 0.3 holds (within 5 deg); 10 off with SE 1 does not; 6 off with SE 1 is not resolved.
  CHECK(verdict(paper_claims({study_case(0, th0 + 4, 0.3, 300, 1)}), "the detachment agrees", "0 %") == "holds");
  CHECK(verdict(paper_claims({study_case(0, th0 + 10, 1, 300, 1)}), "the detachment agrees", "0 %") == "does not hold");
  CHECK(verdict(paper_claims({study_case(0, th0 + 6, 1, 300, 1)}), "the detachment agrees", "0 %") == "not resolved");
  // The trend: a fall of 1 deg per % with SE 0.1 deg per % holds; a flat line within noise is not resolved.
  const auto falls = paper_claims({study_case(0, th0, 1, 320, 0.5), study_case(10, th0, 1, 310, 0.5)});
  CHECK(verdict(falls, "theta of B falls", "all") == "holds");
  const auto flat = paper_claims({study_case(0, th0, 1, 320, 3), study_case(10, th0, 1, 321, 3)});
  CHECK(verdict(flat, "theta of B falls", "all") == "not resolved");
  const auto rises = paper_claims({study_case(0, th0, 1, 300, 0.5), study_case(10, th0, 1, 320, 0.5)});
  CHECK(verdict(rises, "theta of B falls", "all") == "does not hold");
  CHECK(verdict(paper_claims({study_case(0, th0, 1, 320, 1)}), "theta of B falls", "all") == "not resolved");  // one fill
  // Below the theory: per fill, judged against the theory's theta.
  CHECK(verdict(falls, "theta of B lies below", "0 %") == "holds");
  // The table escapes the '|' of |y| in its cells.
  CHECK(paper_claims_markdown(falls).find("\\|y\\|") != std::string::npos);
}

#include "report/resolution_plan.h"

TEST_CASE("resolution plan: the factor that brings the slope's standard error to 0.1 deg per %, and its cost" * doctest::test_suite("liners")) {
  std::vector<StudyCase> cases = {study_case(0, 130, 1, 320, 1.0), study_case(10, 130, 1, 315, 1.0)};
  for (auto& c : cases) {
    c.summary.put_count("flights_landing", 200);
    c.summary.put_number("statistics_window_s", 4.0);
    c.summary.put_number("wall_s_per_simulated_s", 10.0);
  }
  const ResolutionPlan p = plan_resolution(cases);
  REQUIRE(p.ok);
  // Two points 10 % apart with SE 1 deg each: slope SE sqrt(2)/10 = 0.141 deg per %; (0.141/0.1)^2 = 2.
  CHECK(p.slope == doctest::Approx(-0.5));
  CHECK(p.slope_se == doctest::Approx(std::sqrt(2.0) / 10));
  CHECK(p.factor == doctest::Approx(2.0));
  const Scene& s = cases[0].scene;
  CHECK(p.fills[0].flights_needed == doctest::Approx(400));
  CHECK(p.fills[0].rotation_needed_s == doctest::Approx(s.run.startup_s + 8.0));
  CHECK(p.fills[0].wall_needed_s == doctest::Approx(10.0 * (s.run.settle_s + s.run.startup_s + 8.0)));
  CHECK(resolution_plan_markdown(p, 2).find("--fidelity resolved") != std::string::npos);
  CHECK(resolution_plan_markdown(p, 2).find("needs 2.0 times the statistics") != std::string::npos);
  CHECK_FALSE(plan_resolution({cases[0]}).ok);  // one fill level: no slope
  // Runs that already reach the target say so, not "needs 0.5 times".
  for (auto& c : cases) c.summary.put_number("theta_B_median_deg", c.summary.number("theta_B_median_deg"), 0.5, 200);
  const ResolutionPlan q = plan_resolution(cases);
  REQUIRE(q.ok);
  CHECK(q.factor == doctest::Approx(0.5));
  const std::string md = resolution_plan_markdown(q, 2);
  CHECK(md.find("These runs reach the standard error") != std::string::npos);
  CHECK(md.find("needs") == std::string::npos);
  CHECK(md.find("seeds") == std::string::npos);
}

#include "report/study_report.h"

TEST_CASE("study: the shell-impact peak and the power get the same weighted fill fit as theta_B" * doctest::test_suite("liners")) {
  std::vector<StudyCase> cases = {study_case(0, 130, 1, 320, 1.0), study_case(10, 130, 1, 315, 1.0)};
  cases[0].summary.put_number("theta_peak_shell_deg", 330.0, 0.5, 16);
  cases[1].summary.put_number("theta_peak_shell_deg", 336.0, 1.5, 16);
  const LinearFit f = fill_fit(cases, "theta_peak_shell_deg");
  REQUIRE(f.ok);
  CHECK(f.b == doctest::Approx(0.6));
  CHECK(f.slope_se_unscaled() == doctest::Approx(std::sqrt(0.5 * 0.5 + 1.5 * 1.5) / 10));
  CHECK(theta_b_fit(cases).b == doctest::Approx(-0.5));
  // A run without shell impacts (no peak) gives no fit, not a line through NaN.
  StudyCase bare = study_case(5, 130, 1, 318, 1.0);
  cases.push_back(bare);
  CHECK_FALSE(fill_fit({cases[2], bare}, "theta_peak_shell_deg").ok);
}

TEST_CASE("study: theta_B medians on both sides of C are fitted and judged on one branch, [90, 450)" * doctest::test_suite("liners")) {
  // The resolved study's 15 % landings centred 7 deg past C: stored as 7.1 (summary.json wraps to [0, 360)),
  // it must be read as 367.1 beside 347.3 at 10 %, a rise, not a fall of 340 deg.
  std::vector<StudyCase> cases = {study_case(0, 128, 1, 338.4, 0.3), study_case(5, 122, 1, 343.1, 0.6), study_case(10, 115, 1, 347.3, 1.0),
                                  study_case(15, 115, 1, 7.1, 3.1)};
  CHECK(study_number(cases[3], "theta_B_median_deg") == doctest::Approx(367.1));
  CHECK(study_number(cases[3], "detach_theta_median_deg") == doctest::Approx(115));  // on the branch already
  const LinearFit f = theta_b_fit(cases);
  REQUIRE(f.ok);
  CHECK(f.b == doctest::Approx(1.047).epsilon(0.001));  // weighted least squares of these points, by hand: 1.0473 +- 0.0817
  CHECK(f.slope_se_unscaled() == doctest::Approx(0.0817).epsilon(0.002));
  // Not below the theory (330.4 deg at 15 %): 367.1 is above it.
  CHECK(verdict(paper_claims(cases), "theta of B lies below", "15 %") == "does not hold");
}

#include "report/block_median.h"

TEST_CASE("batch means of theta_B: a steady run's blocks agree, a drifting run's block error shows the drift" * doctest::test_suite("liners")) {
  auto flights = [](double drift_deg) {
    std::vector<FlightRow> rows;
    for (int i = 0; i < 600; ++i) {
      FlightRow r;
      r.in_window = true;
      r.flight.lands_below_axis = true;
      r.flight.t_detach_s = 1.0 + 0.01 * i;                              // 1 ... 7 s
      const double spread = 10.0 * std::sin(1.7 * i);                    // +-10 deg, the same in every block
      double th = 350.0 + spread + drift_deg * (r.flight.t_detach_s - 1.0) / 6.0;  // drifting by drift_deg over the window
      if (th >= 360) th -= 360;                                          // stored as flights.csv stores it
      r.flight.theta_B_deg = th;
      r.flight.t_D_s = r.flight.t_detach_s + 0.9;
      rows.push_back(r);
    }
    FlightRow out;  // outside the window, and one that did not land below the axis: both left out
    out.flight.t_detach_s = 3.0, out.flight.theta_B_deg = 100, out.flight.lands_below_axis = true;
    rows.push_back(out);
    return rows;
  };
  const BlockMedian steady = theta_b_block_median(flights(0), 1.0, 7.0, 6);
  REQUIRE(steady.ok);
  CHECK(steady.counts == std::vector<int>(6, 100));
  CHECK(steady.mean == doctest::Approx(350).epsilon(0.003));
  CHECK(steady.se < 1.0);
  // Drifting 30 deg over the window (across C: 350 -> 380, stored wrapped): the blocks step ~5 deg apart.
  const BlockMedian drift = theta_b_block_median(flights(30), 1.0, 7.0, 6);
  REQUIRE(drift.ok);
  CHECK(drift.medians.front() < 355);
  CHECK(drift.medians.back() > 375);  // on the branch [90, 450), not 15
  CHECK(drift.mean == doctest::Approx(365).epsilon(0.005));
  CHECK(drift.se > 3.0);
  // Too few landings per block: not ok.
  CHECK_FALSE(theta_b_block_median(flights(0), 1.0, 7.0, 200).ok);
  CHECK_FALSE(theta_b_block_median(std::string("/nonexistent/flights.csv"), 1.0, 7.0, 6).ok);
}

TEST_CASE("study: the batch-means slope needs every fill level's blocks" * doctest::test_suite("liners")) {
  std::vector<StudyCase> cases = {study_case(0, 128, 1, 338, 0.3), study_case(10, 115, 1, 348, 1.0)};
  for (auto& c : cases) c.theta_b_blocks.ok = true, c.theta_b_blocks.mean = c.summary.number("theta_B_median_deg"), c.theta_b_blocks.se = 1.0;
  const LinearFit f = theta_b_block_fit(cases);
  REQUIRE(f.ok);
  CHECK(f.b == doctest::Approx(1.0));
  cases[1].theta_b_blocks.ok = false;  // a run whose landings stop part way: no slope over the rest
  CHECK_FALSE(theta_b_block_fit(cases).ok);
}
