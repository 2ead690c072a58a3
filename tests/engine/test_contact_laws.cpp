// The DEM's contact stiffness from the materials (the linear modulus rule and Hertz-Mindlin), the step it
// sets, the refusals of inconsistent stiffness keys, and the overlap statistics both engines report.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "engine/dem/dem_contact_model.h"
#include "engine/dem/dem_engine.h"
#include "engine/overlap_histogram.h"
#include "engine_helpers.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"

using namespace millsim;
using namespace millsim::test;

namespace {

constexpr double kPi = std::numbers::pi;

/// E* of two materials, written out: 1 / ((1 - nu1^2) / E1 + (1 - nu2^2) / E2).
double e_star(const MaterialSpec& a, const MaterialSpec& b) {
  return 1 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_Pa + (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus_Pa);
}

/// Two particles head-on along y at closing speed v (radii r1, r2, masses m1, m2), stepped through the
/// contact. Returns the restitution, the duration of the overlap and the deepest overlap the engine
/// reported (Frame::overlaps) relative to the smaller radius.
struct HeadOn {
  double restitution = 0, overlap_duration_s = 0, max_overlap_rel = 0, max_overlap_direct_rel = 0;
};
HeadOn head_on(const Scene& s, double v, double r1, double m1, double r2, double m2, Species sp2 = Species::Ball) {
  const double gap = 0.37 * v * 1e-3;  // a touch part-way through a step
  const double v1 = v * m2 / (m1 + m2), v2 = -v * m1 / (m1 + m2);
  Particle b = ball({0, r2 + gap, 0}, r2, m2, {0, v2, 0});
  b.species = sp2;
  Charge c = charge_of({ball({0, -r1 - gap, 0}, r1, m1, {0, v1, 0}), b});
  DemEngine e(s, c);
  HeadOn out;
  bool touched = false;
  double t_touch = 0;
  for (int n = 0; n < 10000000; ++n) {
    e.step();
    const Frame& f = e.frame();
    const double overlap = r1 + r2 - (f.position_m[1] - f.position_m[0]).norm();
    if (overlap > 0) {
      if (!touched) t_touch = f.time_s, touched = true;
      out.max_overlap_direct_rel = std::max(out.max_overlap_direct_rel, overlap / std::min(r1, r2));
      for (double m : f.overlaps.max_rel) out.max_overlap_rel = std::max(out.max_overlap_rel, m);
    } else if (touched) {
      out.overlap_duration_s = f.time_s - t_touch;
      break;
    }
  }
  const Frame& f = e.frame();
  out.restitution = (f.velocity_m_s[1].y() - f.velocity_m_s[0].y()) / v;
  return out;
}

Scene collision(double e, DemContactLaw law = DemContactLaw::Linear) {
  Scene s = collision_scene(EngineKind::Dem, e);
  s.engine.dem.contact_law = law;
  s.engine.dem.dt_fraction = 0.02;
  return s;
}

}  // namespace

TEST_SUITE("dem") {
  TEST_CASE("Hertz response: the elastic limit is Hertz's (duration 3.2181, peak (5/4)^(2/5)); alpha from e gives e back") {
    const HertzResponse elastic = hertz_response(0.0);
    CHECK(elastic.restitution == doctest::Approx(1.0).epsilon(1e-6));
    // 2 (5/4)^(2/5) int_0^1 du / sqrt(1 - u^(5/2)) = 3.21809: t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5) with K = 4/3 E* sqrt(R*).
    CHECK(elastic.duration == doctest::Approx(3.21809).epsilon(2e-5));
    CHECK(elastic.peak == doctest::Approx(std::pow(1.25, 0.4)).epsilon(1e-6));
    for (double e : {0.95, 0.6, 0.3, 0.1, 0.03, kDemMinRestitution}) {
      const double alpha = hertz_damping_for_restitution(e);
      const HertzResponse r = hertz_response(alpha);
      INFO("e = " << e << ", alpha = " << alpha);
      CHECK(r.restitution == doctest::Approx(e).epsilon(1e-7));
      CHECK(r.duration > 0);
      CHECK(r.peak < elastic.peak);
    }
    // More damping, less bounce.
    CHECK(hertz_damping_for_restitution(0.3) > hertz_damping_for_restitution(0.6));
  }

  TEST_CASE("linear modulus rule: k_n = pi E* min(r)^2 / (r_i + r_j), a wall pi E* r, E* of the two materials; the peak overlap as predicted") {
    Scene s = collision(0.3);
    s.materials.coal.youngs_modulus_Pa = 2e7;
    s.materials.coal.poisson_ratio = 0.25;
    const double rb = 0.025, rc = 0.01, mb = 0.5, mc = 5e-3;
    Particle coal = ball({0, 0.2, 0}, rc, mc);
    coal.species = Species::Coal;
    const Charge c = charge_of({ball({0, 0, 0}, rb, mb), coal});
    const ContactTable t = DemEngine(s, c).contact_table();
    const ContactLaw& bc = t[PairType::BallCoal];
    const double es = e_star(s.materials.ball, s.materials.coal);
    CHECK(bc.effective_modulus_Pa == doctest::Approx(es).epsilon(1e-12));
    CHECK(bc.kn_coeff * bc.pair_geometry(rb, rc) == doctest::Approx(kPi * es * rc * rc / (rb + rc)).epsilon(1e-12));
    const ContactLaw& cw = t[PairType::CoalWall];
    CHECK(cw.kn_coeff * cw.wall_geometry(rc) == doctest::Approx(kPi * e_star(s.materials.coal, s.materials.liner) * rc).epsilon(1e-12));
    CHECK(bc.kt_coeff == doctest::Approx(s.engine.dem.tangential_ratio * bc.kn_coeff).epsilon(1e-12));
    // A ball-coal impact: restitution, duration and deepest overlap against the analytic linear contact.
    const double m_eff = mb * mc / (mb + mc), k = kPi * es * rc * rc / (rb + rc);
    for (double v : {0.5, 3.0}) {
      const HeadOn h = head_on(s, v, rb, mb, rc, mc, Species::Coal);
      const double peak = bc.peak_overlap_m(m_eff, k, v) / rc;
      INFO("v = " << v << ": e " << h.restitution << ", max overlap " << h.max_overlap_rel << " (analytic " << peak << ")");
      CHECK(h.restitution == doctest::Approx(0.3).epsilon(0.01));
      CHECK(h.max_overlap_rel == doctest::Approx(peak).epsilon(0.005));
      CHECK(h.max_overlap_rel == h.max_overlap_direct_rel);  // the engine's record is the frames' deepest
      // The overlap outlasts the force a little (the clamp ends the force first).
      CHECK(h.overlap_duration_s >= bc.duration_s(m_eff, k, v) * 0.99);
    }
  }

  TEST_CASE("Hertz-Mindlin head-on: the set restitution at any speed, duration and peak overlap as Hertz and Tsuji give") {
    for (double e_set : {0.3, 0.8}) {
      Scene s = collision(e_set, DemContactLaw::HertzMindlin);
      const double r = 0.025, m = 0.5, m_eff = 0.25;
      const ContactTable t = DemEngine(s, charge_of({ball({0, 0, 0}, r, m)})).contact_table();
      const ContactLaw& bb = t[PairType::BallBall];
      const double es = e_star(s.materials.ball, s.materials.ball);
      const double K = 4.0 / 3.0 * es * std::sqrt(r / 2);
      CHECK(bb.kn_coeff * bb.pair_geometry(r, r) == doctest::Approx(K).epsilon(1e-12));
      for (double v : {0.3, 1.0, 5.0}) {
        // The step: the shortest contact at the scene's impact speed (faster than these), so at least 50 steps here.
        const HeadOn h = head_on(s, v, r, m, r, m);
        const double tc = bb.duration_s(m_eff, K, v), peak = bb.peak_overlap_m(m_eff, K, v) / r;
        INFO("e_set " << e_set << ", v = " << v << ": e " << h.restitution << ", overlap lasted " << h.overlap_duration_s << " s (force "
                      << tc << " s), max overlap " << h.max_overlap_rel << " (predicted " << peak << ")");
        CHECK(h.restitution == doctest::Approx(e_set).epsilon(0.01));
        CHECK(h.max_overlap_rel == doctest::Approx(peak).epsilon(0.01));
        // The overlap outlasts the force (the clamp ends it first; the pair then parts at e v).
        CHECK(h.overlap_duration_s >= 0.98 * tc);
      }
    }
  }

  TEST_CASE("the step: dt_fraction x the shortest contact of the lightest pair at the fastest impact, named with its pair") {
    Scene s = load_scene(MILLSIM_SCENES_DIR "/paper/fill5.toml", {"engine.kind=dem", "run.slice_length_m=0.1"});
    const Charge c = build_charge(s);
    const ContactTable t = make_contact_table(s, c);
    // Coal-coal and coal-wall contacts of the smallest coal last alike (m/2 on pi E* r / 2 against m on pi E* r).
    CHECK((t.shortest_pair == PairType::CoalCoal || t.shortest_pair == PairType::CoalWall));
    const double rc = 0.01, mc = 4.0 / 3 * kPi * rc * rc * rc * 1300;
    const ContactLaw& cw = t[PairType::CoalWall];
    const double k = cw.kn_coeff * cw.wall_geometry(rc);
    CHECK(t.shortest_duration_s == doctest::Approx(cw.duration_s(mc, k, 1.0)).epsilon(1e-6));
    // 10 mm coal of 1300 kg/m^3 at the default modulus: 0.161 ms (a mean ball-ball contact: 1.00 ms).
    CHECK(t.shortest_duration_s == doctest::Approx(1.61e-4).epsilon(0.01));
    const ContactLaw& bb = t[PairType::BallBall];
    CHECK(bb.duration_s(bb.ref_mass_kg, bb.ref_kn, 1.0) == doctest::Approx(1.0e-3).epsilon(0.005));
    std::string rule;
    const double dt = DemEngine::checked_dt(s, c, &rule);
    CHECK(dt == doctest::Approx(0.1 * t.shortest_duration_s).epsilon(1e-12));
    CHECK(rule.find(pair_type_name(t.shortest_pair)) != std::string::npos);
    CHECK(rule.find("m/s") != std::string::npos);
  }

  TEST_CASE("stiffness keys: one given for another rule, Hertz-Mindlin with a fixed stiffness, or a constant of 0 are refused by name") {
    const std::string lab = MILLSIM_SCENES_DIR "/lab/lab_mill.toml";
    const auto refused = [&](const std::vector<std::string>& sets, const std::string& key) {
      try {
        load_scene(lab, sets);
      } catch (const InputError& e) {
        const std::string msg = e.what();
        INFO(msg);
        CHECK(msg.find(key) != std::string::npos);
        CHECK(msg.find("allowed") != std::string::npos);
        return;
      }
      FAIL("accepted: " << sets.back());
    };
    refused({"engine.dem.contact_time_s=2e-3"}, "engine.dem.contact_time_s");
    refused({"engine.dem.stiffness_N_m=1e6"}, "engine.dem.stiffness_N_m");
    refused({"engine.dem.stiffness=constant"}, "engine.dem.stiffness_N_m");
    refused({"engine.dem.contact_law=hertz_mindlin", "engine.dem.stiffness=contact_time"}, "engine.dem.stiffness");
    // The named options still run.
    const Scene a = load_scene(lab, {"engine.dem.stiffness=contact_time", "engine.dem.contact_time_s=2e-3"});
    CHECK(a.engine.dem.contact_time_s == 2e-3);
    const Scene b = load_scene(lab, {"engine.dem.stiffness=constant", "engine.dem.stiffness_N_m=1e6", "engine.kind=dem"});
    const Charge c = charge_of({ball({0, 0, 0}, 0.01, 0.03)});
    CHECK(make_contact_table(b, c)[PairType::BallWall].kn_coeff == 1e6);
  }
}

TEST_SUITE("health") {
  TEST_CASE("overlap histogram: every value falls in the bin whose edges hold it; quantiles within a bin's width; the maximum exact") {
    std::mt19937_64 g(5);
    std::uniform_real_distribution<double> u(-6, 0.5);  // 1e-6 to 3 radii (the bins reach 8)
    OverlapHistogram h;
    std::vector<double> values;
    for (int i = 0; i < 200000; ++i) {
      const double x = std::pow(10.0, u(g));
      const int k = OverlapHistogram::bin(x);
      REQUIRE(k >= 0);
      REQUIRE(k < OverlapHistogram::kBins);
      CHECK_MESSAGE((OverlapHistogram::lower_edge(k) <= x && x < OverlapHistogram::upper_edge(k)), "x = " << x << ", bin " << k);
      h.add(PairType::CoalWall, x);
      values.push_back(x);
    }
    OverlapTally t;
    t.add(h);
    t.add(h);  // twice: the same quantiles
    std::sort(values.begin(), values.end());
    CHECK(t.total(PairType::CoalWall) == 400000);
    CHECK(t.total(PairType::BallBall) == 0);
    CHECK(std::isnan(t.quantile(PairType::BallBall, 0.5)));
    const double width = 1.0 + 1.0 / OverlapHistogram::kSubBins;  // the widest bin's upper / lower edge
    for (double q : {0.5, 0.9, 0.99}) {
      const double exact = values[size_t(q * values.size())];
      const double est = t.quantile(PairType::CoalWall, q);
      INFO("q = " << q << ": " << est << " against " << exact);
      CHECK(est / exact < width);
      CHECK(exact / est < width);
    }
    CHECK(t.max_rel[static_cast<int>(PairType::CoalWall)] == values.back());
    CHECK(t.quantile(PairType::CoalWall, 1.0) <= values.back());
  }

  TEST_CASE("overlap meter: both engines report every pair type's contacts, median <= p99 <= max, the max the health monitor's") {
    for (const char* engine : {"bullet", "dem"}) {
      const Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml",
                                 {std::string("engine.kind=") + engine, "run.settle_s=0.3", "run.duration_s=0.8", "run.startup_s=0.3",
                                  "run.spinup_s=0.3", "charge.coal.fill_pct=4", "charge.coal.radius_m=0.006", "outputs.tracker=false",
                                  "outputs.profile=false", "run.warn_overlap_p99_rel=1e-4"});
      const RunOutcome out = run_scene(s, RunOptions{});
      REQUIRE_FALSE(out.failed);
      const Measurements& j = out.summary;
      double max_seen = 0;
      for (const char* p : {"ball_ball", "ball_coal", "coal_coal", "ball_wall", "coal_wall", "ball_end", "coal_end"}) {
        const std::string n = std::string("overlap_") + p;
        INFO(engine << " " << p);
        CHECK(j.count(n + "_contact_steps") > 100);
        const double med = j.number(n + "_median_rel"), p99 = j.number(n + "_p99_rel"), mx = j.number(n + "_max_rel");
        CHECK(med > 0);
        CHECK(med <= p99);
        CHECK(p99 <= mx);
        max_seen = std::max(max_seen, mx);
      }
      // The window's deepest is at most the whole run's, which the health monitor keeps.
      CHECK(max_seen <= j.number("max_overlap_rel"));
      // A bound below every 99th percentile: the summary warns, naming the pair types.
      CHECK(j.text("overlap_warning").find("ball_ball") != std::string::npos);
      CHECK(j.text("overlap_warning").find("run.warn_overlap_p99_rel") != std::string::npos);
    }
  }
}
