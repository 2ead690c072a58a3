// Collision spectra (outputs.collision_spectrum): impacts counted once, in the right bin and pair type, with
// energy 1/2 m* v^2 (both engines); DEM dissipation against the collision's energy loss and against the
// lab mill's drive power; a stopped and resumed DEM run writes the same spectrum; engines without contact
// records are refused.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_helpers.h"
#include "engine/drum_geometry.h"
#include "engine_helpers.h"
#include "observe/collision_spectrum.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"

namespace fs = std::filesystem;
using namespace millsim;
using namespace millsim::test;

namespace {

/// A collision scene with the spectrum on and every step in the statistics window.
Scene spectrum_scene(EngineKind kind, double restitution, double friction = 0.0) {
  Scene s = collision_scene(kind, restitution, friction);
  s.outputs.collision_spectrum = true;
  s.run.startup_s = -s.run.settle_s;
  return s;
}

/// Steps the engine `steps` times and feeds every frame to the spectrum.
struct Driven {
  std::unique_ptr<Engine> engine;
  DrumGeometry geometry;
  CollisionSpectrum spectrum;
  Driven(const Scene& s, const Charge& c) : engine(make_engine(s, c)), geometry(make_drum_geometry(s)) {
    const RunContext ctx{s, geometry, engine->info(), "", nullptr};
    spectrum.begin(ctx, engine->frame());
  }
  void run(int steps) {
    for (int k = 0; k < steps; ++k) {
      engine->step();
      spectrum.observe(engine->frame());
    }
  }
};

/// |a - b| / |b|.
double rel_error(double a, double b) { return std::abs(a - b) / std::abs(b); }

/// Translational and rotational kinetic energy of a frame. J
double kinetic_J(const Frame& f) {
  double e = 0;
  for (size_t i = 0; i < f.size(); ++i)
    e += 0.5 * f.props->mass_kg[i] * f.velocity_m_s[i].squaredNorm() + 0.5 * f.props->inertia_kg_m2[i] * f.omega_rad_s[i].squaredNorm();
  return e;
}

/// Checks that the spectrum holds exactly one impact, of type t, in the bin of energy e (J), with that energy.
void check_single_impact(const CollisionSpectrum& sp, PairType t, double e, double rel_tol) {
  REQUIRE(sp.impacts() == 1);
  const int b = CollisionSpectrum::bin_of(e);
  REQUIRE(b >= 0);
  REQUIRE(b < CollisionSpectrum::kBins);
  // The bin as its printed edges say.
  CHECK(CollisionSpectrum::bin_edge_J(b) <= e);
  CHECK(e < CollisionSpectrum::bin_edge_J(b + 1));
  const auto& h = sp.normal(t);
  CHECK(h.count[size_t(b)] == 1);
  CHECK(rel_error(h.energy_J[size_t(b)], e) < rel_tol);
}

}  // namespace

TEST_CASE("spectrum: bins are 10 per decade from 1e-9 J to 1e2 J, edges as printed" * doctest::test_suite("spectrum")) {
  CHECK(CollisionSpectrum::bin_of(0.0) == -1);
  CHECK(CollisionSpectrum::bin_of(0.99e-9) == -1);
  CHECK(CollisionSpectrum::bin_of(1e-9) == 0);
  CHECK(CollisionSpectrum::bin_of(1.0) == 90);
  CHECK(CollisionSpectrum::bin_of(0.999999) == 89);
  CHECK(CollisionSpectrum::bin_of(1e2) == CollisionSpectrum::kBins);
  for (int b = 0; b < CollisionSpectrum::kBins; ++b) {
    CHECK(CollisionSpectrum::bin_of(CollisionSpectrum::bin_edge_J(b)) == b);
    CHECK(CollisionSpectrum::bin_of(std::nextafter(CollisionSpectrum::bin_edge_J(b + 1), 0.0)) == b);
  }
}

TEST_CASE("spectrum: two balls head-on give one ball-ball impact of 1/2 m* v^2, in both engines" * doctest::test_suite("spectrum")) {
  const double r = 0.025, m1 = 0.5, m2 = 1.0, v = 1.0, gap = 0.0107;
  const double m_star = m1 * m2 / (m1 + m2), e = 0.5 * m_star * v * v;  // kg, J
  for (EngineKind kind : {EngineKind::Dem, EngineKind::Bullet}) {
    INFO("engine " << engine_kind_name(kind));
    const Scene s = spectrum_scene(kind, 0.5);
    const double v1 = v * m2 / (m1 + m2), v2 = -v * m1 / (m1 + m2);
    Driven d(s, charge_of({ball({0, -r - gap, 0}, r, m1, {0, v1, 0}), ball({0, r + gap, 0}, r, m2, {0, v2, 0})}));
    // Closing 2 gap at v, the contact, and as long again apart.
    d.run(int(3 * 2 * gap / v / d.engine->info().dt_s) + 200);
    REQUIRE(d.engine->frame().velocity_m_s[1].y() > d.engine->frame().velocity_m_s[0].y());  // apart again
    // DEM is double precision; Bullet's velocities may be single.
    check_single_impact(d.spectrum, PairType::BallBall, e, kind == EngineKind::Dem ? 1e-12 : 1e-5);
    CHECK(d.spectrum.tangential(PairType::BallBall).below == 1);  // head-on: no tangential energy
  }
}

TEST_CASE("spectrum: a ball dropped on the shell counts as one ball-wall impact" * doctest::test_suite("spectrum")) {
  const double r = 0.025, m = 0.5, v = 0.8, gap = 0.0107;
  for (EngineKind kind : {EngineKind::Dem, EngineKind::Bullet}) {
    INFO("engine " << engine_kind_name(kind));
    const Scene s = spectrum_scene(kind, 0.5);
    Driven d(s, charge_of({ball({0, 0, -s.mill.radius_m + r + gap}, r, m, {0, 0, -v})}));
    d.run(int(3 * gap / v / d.engine->info().dt_s) + 200);
    REQUIRE(d.engine->frame().velocity_m_s[0].z() > 0);  // bounced
    check_single_impact(d.spectrum, PairType::BallWall, 0.5 * m * v * v, kind == EngineKind::Dem ? 1e-12 : 1e-5);
  }
}

TEST_CASE("spectrum: DEM dissipation of a collision is (1 - e^2) of its impact energy" * doctest::test_suite("spectrum")) {
  const double r = 0.025, m1 = 0.5, m2 = 0.8, v = 1.0, gap = 0.0107;
  const double m_star = m1 * m2 / (m1 + m2), e_imp = 0.5 * m_star * v * v;
  // The pair's actual loss differs from the dashpots' work by the integration's own error at the contact's end,
  // which depends on where in a step the contact ends and falls as dt^2: over 15 phases (gaps 10.00-10.98 mm)
  // the worst was 1.2 %, 1.6 % and 4.4 % at dt_fraction 0.1, 0.31 %, 0.45 % and 0.98 % at 0.05 (this test's
  // contact-level step), 0.08 %, 0.11 % and 0.29 % at 0.025. The bounds: 1.5 x the worst at 0.05.
  const std::pair<double, double> cases[] = {{0.3, 4.7e-3}, {0.5, 6.8e-3}, {0.8, 0.015}};
  for (const auto& [e, integration_tol] : cases) {
    INFO("restitution " << e);
    Scene s = spectrum_scene(EngineKind::Dem, e);
    s.engine.dem.dt_fraction = 0.05;
    const double v1 = v * m2 / (m1 + m2), v2 = -v * m1 / (m1 + m2);
    Driven d(s, charge_of({ball({0, -r - gap, 0}, r, m1, {0, v1, 0}), ball({0, r + gap, 0}, r, m2, {0, v2, 0})}));
    d.run(int(3 * 2 * gap / v / d.engine->info().dt_s) + 200);
    const Frame& f = d.engine->frame();
    const double e_out = (f.velocity_m_s[1].y() - f.velocity_m_s[0].y()) / v;
    MESSAGE("e = " << e << ": measured restitution " << e_out << ", dissipated " << d.spectrum.dissipated_J(PairType::BallBall) << " J of " << e_imp
                   << " J (1 - e^2: " << (1 - e * e) * e_imp << " J)");
    // Within a few % of the set restitution's loss (the engine's restitution at this step, 0.297, 0.498 and 0.799,
    // and its integration error) ...
    CHECK(rel_error(d.spectrum.dissipated_J(PairType::BallBall), (1 - e * e) * e_imp) < (e < 0.7 ? 0.03 : 0.06));
    // ... and the energy the pair lost, to the integration's error.
    CHECK(rel_error(d.spectrum.dissipated_J(PairType::BallBall), (1 - e_out * e_out) * e_imp) < integration_tol);
    for (PairType t : {PairType::BallCoal, PairType::CoalCoal, PairType::BallWall, PairType::BallEnd}) CHECK(d.spectrum.dissipated_J(t) == 0.0);
  }
}

TEST_CASE("spectrum: DEM dissipation of an oblique, sliding, spinning collision is the kinetic energy lost" * doctest::test_suite("spectrum")) {
  // Friction caps the tangential spring (sliding), spin and rolling resistance act: every dissipation term.
  const double r = 0.025, m1 = 0.5, m2 = 0.8, gap = 0.0107;
  Scene s = spectrum_scene(EngineKind::Dem, 0.4, 0.3);
  for (auto& p : s.contact.pairs) p.rolling_friction_m = 0.002;
  Particle a = ball({0, -r - gap, 0.01}, r, m1, {0, 0.9, -0.4}), b = ball({0, r + gap, -0.01}, r, m2, {0.2, -0.5, 0.3});
  a.omega_rad_s = {5, 0, -20};
  b.omega_rad_s = {0, 30, 0};
  Driven d(s, charge_of({a, b}));
  const double before = kinetic_J(d.engine->frame());
  d.run(int(3 * 2 * gap / 1.4 / d.engine->info().dt_s) + 400);
  const Frame& f = d.engine->frame();
  REQUIRE(f.contacts[0] == 0);
  REQUIRE((f.position_m[1] - f.position_m[0]).norm() > 2 * r);
  const double lost = before - kinetic_J(f);
  MESSAGE("oblique collision: kinetic energy lost " << lost << " J, dissipation measured " << d.spectrum.dissipated_J(PairType::BallBall) << " J");
  REQUIRE(lost > 0.05 * before);
  CHECK(rel_error(d.spectrum.dissipated_J(PairType::BallBall), lost) < 0.02);  // measured 1.2 %
  REQUIRE(d.spectrum.impacts() == 1);
  CHECK(d.spectrum.tangential(PairType::BallBall).below == 0);  // it had a tangential energy
}

TEST_CASE("spectrum: the lab mill's DEM dissipation matches its drive power" * doctest::test_suite("spectrum")) {
  // 0.5 s of settling, 0.5 s of start-up, then 2 s (2.7 revolutions) of statistics.
  const Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {"engine.kind=dem", "outputs.collision_spectrum=true", "outputs.tracker=false",
                                                                       "outputs.profile=false", "run.duration_s=2.5"});
  const RunOutcome out = run_scene(s, RunOptions{});
  REQUIRE_FALSE(out.failed);
  const Measurements& j = out.summary;
  const double drive = j.number("dissipation_drive_power_W"), diss = j.number("dissipation_W");
  MESSAGE("lab mill, DEM: drive " << drive << " W, dissipation " << diss << " W (ball-ball " << j.number("dissipation_ball_ball_W") << ", ball-wall "
                                  << j.number("dissipation_ball_wall_W") << ", ball-end " << j.number("dissipation_ball_end_W") << "), d(KE+PE)/dt "
                                  << j.number("dissipation_energy_change_W") << " W, relative error " << j.number("dissipation_balance_rel_error")
                                  << "; " << j.count("collision_impacts") << " impacts");
  CHECK(j.text("dissipation_source") == "contacts");
  REQUIRE(drive > 0);
  // The drive power of the summary is the same mean torque times the same speed.
  CHECK(rel_error(drive, j.number("power_W_per_m") * s.run.slice_length_m) < 1e-6);
  // The energy balance: drive = dissipation + d(KE + PE)/dt (measured within 0.3 %); against the drive alone
  // the charge, still gaining energy in this short window, leaves 5 %.
  CHECK(std::abs(diss + j.number("dissipation_energy_change_W") - drive) < 0.01 * drive);
  CHECK(std::abs(j.number("dissipation_balance_rel_error")) < 0.08);
  double sum = 0;
  for (const char* t : {"ball_ball", "ball_coal", "coal_coal", "ball_wall", "coal_wall", "ball_end", "coal_end"})
    sum += j.number(std::string("dissipation_") + t + "_W");
  CHECK(rel_error(sum, diss) < 1e-9);
  CHECK(j.number("dissipation_ball_ball_W") > 0);
  CHECK(j.number("dissipation_ball_wall_W") > 0);
  CHECK(j.count("collision_impacts") > 1000);
}

TEST_CASE("spectrum: a DEM run stopped and resumed writes the same collision_spectrum.csv" * doctest::test_suite("spectrum")) {
  const Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {"engine.kind=dem", "outputs.collision_spectrum=true", "outputs.tracker=false",
                                                                       "outputs.profile=false", "run.settle_s=0.3", "run.duration_s=1.0"});
  const std::string a = temp_dir("spectrum_full"), b = temp_dir("spectrum_part");
  RunOptions full;
  full.out_dir = a;
  const RunOutcome ra = run_scene(s, full);
  RunOptions part;
  part.out_dir = b;
  part.stop_at_s = 0.7;  // in the statistics window
  const RunOutcome rb = run_scene(s, part);
  REQUIRE(rb.stopped);
  RunOptions again;
  again.out_dir = b;
  again.resume = rb.checkpoint;
  const RunOutcome rc = run_scene(s, again);
  CHECK(rc.state_hash == ra.state_hash);
  const std::string csv = slurp(a + "/collision_spectrum.csv");
  CHECK(csv.size() > 1000);
  CHECK(csv == slurp(b + "/collision_spectrum.csv"));
  for (const char* k : {"dissipation_W", "dissipation_drive_power_W", "dissipation_energy_change_W", "collision_impact_power_W"})
    CHECK(ra.summary.number(k) == rc.summary.number(k));
  CHECK(ra.summary.count("collision_impacts") == rc.summary.count("collision_impacts"));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("spectrum: DEM statistics are the same for one thread and two" * doctest::test_suite("spectrum")) {
  std::string csv[2];
  for (int threads : {1, 2}) {
    const std::string d = temp_dir("spectrum_threads" + std::to_string(threads));
    const Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml",
                               {"engine.kind=dem", "outputs.collision_spectrum=true", "outputs.tracker=false", "outputs.profile=false",
                                "run.settle_s=0.3", "run.startup_s=0.2", "run.spinup_s=0.2", "run.duration_s=0.5",
                                "engine.dem.thread_policy=\"fixed\"", "engine.dem.threads=" + std::to_string(threads)});
    RunOptions o;
    o.out_dir = d;
    run_scene(s, o);
    csv[threads - 1] = slurp(d + "/collision_spectrum.csv");
    fs::remove_all(d);
  }
  CHECK(csv[0].size() > 1000);
  CHECK(csv[0] == csv[1]);
}

TEST_CASE("spectrum: an engine that records no contacts is refused, naming the key" * doctest::test_suite("spectrum")) {
  Scene s = spectrum_scene(EngineKind::Dem, 0.5);
  s.outputs.collision_spectrum = false;  // the engine then records nothing
  auto e = make_engine(s, charge_of({ball({0, 0, 0}, 0.02, 0.3)}));
  const DrumGeometry g = make_drum_geometry(s);
  CollisionSpectrum sp;
  try {
    sp.begin(RunContext{s, g, e->info(), "", nullptr}, e->frame());
    FAIL("accepted");
  } catch (const InputError& x) {
    CHECK(std::string(x.what()).find("outputs.collision_spectrum") != std::string::npos);
    CHECK(std::string(x.what()).find("allowed") != std::string::npos);
  }
}
