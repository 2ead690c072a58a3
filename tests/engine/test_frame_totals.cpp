// FrameTotals (engine/frame_totals.h): the DEM engine sums them in its own order of the particles, on its
// threads with each step, the same bits on one thread and on two, and within round-off of the frame's own
// sums (the order of the additions differs); the observers that read them get what their own loops would.
// Frames on demand (Engine::complete_frame, Observer::reads): the steps leave the parts no observer asked for
// stale and change nothing else.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "charge/charge.h"
#include "engine/dem/dem_engine.h"
#include "engine/frame_totals.h"
#include "observe/charge_state.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/state_archive.h"

using namespace millsim;

namespace {
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

namespace {
/// The lab mill with 6 mm coal. These tests are of the frame's machinery, not of the contact law: the
/// contact-time rule (1 ms for every mean-mass pair) keeps their 2000-3000 steps 0.14-0.2 s, in which the charge
/// falls onto the shell (coal of 6 mm at the lab's modulus lasts 0.19 ms: four times the steps).
Scene lab_with_coal(int threads) {
  return load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml",
                    {"engine.kind=dem", "engine.dem.threads=" + std::to_string(threads), "engine.dem.thread_policy=\"fixed\"", "charge.coal.fill_pct=3",
                     "charge.coal.radius_m=0.006", "engine.dem.stiffness=contact_time"});
}
/// The sums of a, b by name, for the checks below.
std::vector<std::tuple<const char*, double, double>> sums(const FrameTotals& a, const FrameTotals& b) {
  return {{"mass", a.mass_kg, b.mass_kg},
          {"kinetic", a.kinetic_J, b.kinetic_J},
          {"potential", a.potential_J, b.potential_J},
          {"angular momentum", a.angular_momentum_x, b.angular_momentum_x},
          {"gravity torque", a.gravity_torque_x, b.gravity_torque_x},
          {"mass moment y", a.mass_moment.y(), b.mass_moment.y()},
          {"translational kinetic", a.translational_kinetic_J, b.translational_kinetic_J},
          {"ball speeds", a.ball_speed_sum_m_s, b.ball_speed_sum_m_s}};
}
/// The maxima and counts of a, b by name: the same whatever the order of the particles.
std::vector<std::tuple<const char*, double, double>> extremes(const FrameTotals& a, const FrameTotals& b) {
  return {{"max speed", a.max_speed2, b.max_speed2},
          {"max radial", a.max_radial2, b.max_radial2},
          {"max |x|", a.max_abs_x, b.max_abs_x},
          {"highest airborne z", a.highest_airborne_z_m, b.highest_airborne_z_m},
          {"fastest", double(a.fastest), double(b.fastest)},
          {"max ball speed", a.max_ball_speed2, b.max_ball_speed2},
          {"fastest ball", double(a.fastest_ball), double(b.fastest_ball)},
          {"airborne", double(a.airborne_balls), double(b.airborne_balls)},
          {"above the axis", double(a.airborne_above_axis), double(b.airborne_above_axis)},
          {"contacts", double(a.contact_sum), double(b.contact_sum)}};
}
}  // namespace

TEST_CASE("frame totals: the DEM engine's, in its order of the particles, are the same bits on one thread and two, and the frame's sums to round-off" *
          doctest::test_suite("dem")) {
  const Scene s = lab_with_coal(2), s1 = lab_with_coal(1);
  const Charge c = build_charge(s);
  REQUIRE(c.particles.size() > 2 * kFrameTotalsBlock);  // more than one block, with a part block at the end
  DemEngine e(s, c), e1(s1, c);
  for (int k = 0; k < 2000; ++k) e.step(), e1.step();  // 0.14 s: the charge has fallen into contact
  const Frame& f = e.frame();
  REQUIRE(f.totals_valid);
  REQUIRE(e1.frame().totals_valid);
  for (const auto& [name, a, b] : sums(f.totals, e1.frame().totals)) {
    INFO("two threads against one: " << std::string(name));
    CHECK(same_bits(a, b));
  }
  for (const auto& [name, a, b] : extremes(f.totals, e1.frame().totals)) {
    INFO("two threads against one: " << std::string(name));
    CHECK(same_bits(a, b));
  }
  Frame copy = f;
  copy.totals_valid = false;
  const FrameTotals serial = frame_totals(copy, s.run.gravity_m_s2), engine = f.totals;
  for (const auto& [name, a, b] : sums(engine, serial)) {
    INFO("engine against the frame's blocks: " << std::string(name));
    CHECK(a == doctest::Approx(b).epsilon(1e-12));
  }
  for (const auto& [name, a, b] : extremes(engine, serial)) {
    INFO("engine against the frame's blocks: " << std::string(name) << ": " << a << " against " << b);
    CHECK(same_bits(a, b));
  }
  CHECK(engine.contact_sum > 0);
  CHECK(engine.finite);
  // Against a plain loop over the particles, to round-off (the blocks change only the order of the sums).
  double kinetic = 0, mass = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    kinetic += 0.5 * f.props->mass_kg[i] * f.velocity_m_s[i].squaredNorm() + 0.5 * f.props->inertia_kg_m2[i] * f.omega_rad_s[i].squaredNorm();
    mass += f.props->mass_kg[i];
  }
  CHECK(kinetic > 0);
  CHECK(engine.kinetic_J == doctest::Approx(kinetic).epsilon(1e-12));
  CHECK(charge_sums(f, s.run.gravity_m_s2).mass_kg == doctest::Approx(mass).epsilon(1e-12));
  // The balls' part (ChargeMotion, ChargeProfile), against a plain loop: a ball flies when it touches no ball
  // and no wall (coal does not hold it up), and cataracts when it flies above the axis.
  double speed = 0, highest = -1e300;
  int airborne = 0, above = 0;
  REQUIRE(f.props->balls > 0);
  REQUIRE(f.props->balls < int(f.size()));  // coal after the balls: not counted
  for (int i = 0; i < f.props->balls; ++i) {
    speed += f.velocity_m_s[size_t(i)].norm();
    if (f.ball_wall_contacts[size_t(i)] != 0) continue;
    ++airborne;
    if (f.position_m[size_t(i)].z() > 0) ++above, highest = std::max(highest, f.position_m[size_t(i)].z());
  }
  CHECK(speed > 0);
  CHECK(engine.ball_speed_sum_m_s == doctest::Approx(speed).epsilon(1e-12));
  CHECK(engine.airborne_balls == airborne);
  CHECK(engine.airborne_above_axis == above);
  CHECK(engine.highest_airborne_z_m == highest);
  // A frame without contact counts has no airborne balls to count (and reads none).
  Frame bare = copy;
  bare.contacts.clear();
  bare.ball_wall_contacts.clear();
  CHECK(frame_totals(bare, s.run.gravity_m_s2).airborne_balls == 0);
  CHECK(frame_totals(bare, s.run.gravity_m_s2).contact_sum == 0);
  CHECK(frame_totals(bare, s.run.gravity_m_s2).ball_speed_sum_m_s == serial.ball_speed_sum_m_s);
  // A non-finite particle: the totals say so (the health monitor then checks the particles one by one).
  copy.velocity_m_s[7].y() = std::nan("");
  CHECK_FALSE(frame_totals(copy, s.run.gravity_m_s2).finite);
  CHECK(frame_totals(copy, s.run.gravity_m_s2).fastest != 7);
}

namespace {
/// One more step of both: `lazy`'s frame (holding only `stale_parts`) cannot be checkpointed; completing it
/// brings it to full's state.
void stale_until_completed(DemEngine& lazy, DemEngine& full, FrameParts stale_parts) {
  lazy.step();
  full.step();
  REQUIRE(lazy.frame().current == stale_parts);
  StateWriter w;
  CHECK_THROWS_AS(lazy.save_state(w), std::logic_error);
  lazy.complete_frame(FrameParts::all);
  CHECK(lazy.frame().current == FrameParts::all);
  CHECK(state_hash(lazy.frame()) == state_hash(full.frame()));
}
}  // namespace

TEST_CASE("frames on demand: asked for the totals only, the DEM's steps leave the particles and wall contacts stale and change nothing else; complete_frame brings them" *
          doctest::test_suite("dem")) {
  const Scene s = lab_with_coal(2);
  const Charge c = build_charge(s);
  DemEngine full(s, c), lazy(s, c);
  std::size_t most_walls = 0;
  for (int k = 1; k <= 3000; ++k) {  // 0.2 s: the charge falls onto the shell
    full.step();
    lazy.step();
    const Frame &a = full.frame(), &b = lazy.frame();
    REQUIRE(a.current == FrameParts::all);
    // The first step copies all (nothing was asked before it); from the third on, what the two before asked.
    if (k >= 3) REQUIRE(b.current == FrameParts::totals);
    REQUIRE(b.step == a.step);
    REQUIRE(same_bits(b.drum_torque_Nm, a.drum_torque_Nm));
    REQUIRE(same_bits(b.max_overlap_rel, a.max_overlap_rel));
    for (const auto& [name, x, y] : sums(b.totals, a.totals)) {
      INFO(name);
      REQUIRE(same_bits(x, y));
    }
    lazy.complete_frame(k % 300 == 0 ? FrameParts::all : FrameParts::totals);
    if (k % 300 == 0) {
      REQUIRE(b.current == FrameParts::all);
      REQUIRE(state_hash(b) == state_hash(a));
      REQUIRE(b.contacts == a.contacts);
      REQUIRE(b.ball_wall_contacts == a.ball_wall_contacts);
      for (size_t i = 0; i < a.size(); ++i) REQUIRE(b.omega_rad_s[i] == a.omega_rad_s[i]);
      // The wall contacts of the step, in the same order, bit for bit.
      most_walls = std::max(most_walls, a.wall_contacts.size());
      REQUIRE(b.wall_contacts.size() == a.wall_contacts.size());
      for (size_t q = 0; q < a.wall_contacts.size(); ++q) {
        const WallContact &p = a.wall_contacts[q], &r = b.wall_contacts[q];
        REQUIRE(r.particle == p.particle);
        REQUIRE(r.wall == p.wall);
        REQUIRE(r.point_m == p.point_m);
        REQUIRE(r.normal == p.normal);
        REQUIRE(same_bits(r.normal_impulse_Ns, p.normal_impulse_Ns));
        REQUIRE(r.tangential_impulse_Ns == p.tangential_impulse_Ns);
        REQUIRE(same_bits(r.overlap_m, p.overlap_m));
      }
    }
  }
  MESSAGE("most wall contacts in a compared frame: " << most_walls);
  CHECK(most_walls > 20);
  // A stale frame cannot be checkpointed; switching back completes it.
  stale_until_completed(lazy, full, FrameParts::totals);
}

namespace {
/// An observer that reads every particle on every step (Observer's defaults): with it a run copies every frame.
struct ReadsEverything final : Observer {
  void observe(const Frame&) override {}
  void finish(Measurements&, bool) override {}
};
/// The run of `scene` with its own observers, and with ReadsEverything beside them.
std::pair<RunOutcome, RunOutcome> run_lazy_and_full(const Scene& scene) {
  ReadsEverything all;
  RunOptions full;
  full.extra_observers.push_back(&all);
  return {run_scene(scene, RunOptions{}), run_scene(scene, full)};
}
}  // namespace

TEST_CASE("frames on demand: a run whose observers read only totals gives the outputs of one that reads particles every step" *
          doctest::test_suite("dem")) {
  // The profile reads the particles at its ticks only, so with the tracker off every observer of the run
  // reads the frame's totals on most steps, and the run takes its frames on demand; beside an observer that
  // reads every particle every step, every frame is copied.
  for (const char* engine : {"dem", "bullet"}) {
    INFO(engine);
    const Scene scene = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml",
                                   {std::string("engine.kind=") + engine, "run.settle_s=0.1", "run.spinup_s=0.05", "run.startup_s=0.05",
                                    "run.duration_s=0.2", "outputs.tracker=false", "outputs.shell_impacts=false", "outputs.profile=true"});
    const auto [lazy, full] = run_lazy_and_full(scene);
    REQUIRE_FALSE(lazy.failed);
    REQUIRE_FALSE(full.failed);
    CHECK(lazy.state_hash == full.state_hash);
    for (const char* key : {"power_W_per_m", "torque_Nm", "torque_balance_rel_error", "mean_ball_speed_m_s", "cataracting_ball_fraction",
                            "airborne_ball_fraction", "highest_cataract_z_m", "com_angle_deg", "corotating_ball_fraction"}) {
      INFO(key);
      REQUIRE(full.summary.has(key));
      CHECK(same_bits(lazy.summary.number(key), full.summary.number(key)));
    }
  }
}

TEST_CASE("coal on demand: the tracker and the profile in a coal charge give what they give when every frame is copied" *
          doctest::test_suite("dem")) {
  // The tracker reads the balls and the wall contacts on every step, the profile the particles at its ticks:
  // the DEM keeps the balls' entries of the frame current and copies the coal's only when the profile asks.
  Scene scene = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml",
                           {"engine.kind=dem", "engine.dem.threads=2", "engine.dem.thread_policy=\"fixed\"", "charge.coal.fill_pct=3",
                            "charge.coal.radius_m=0.006", "run.settle_s=0.2", "run.spinup_s=0.05", "run.startup_s=0.05", "run.duration_s=0.6",
                            "outputs.tracker=true", "outputs.profile=true", "outputs.shell_impacts=false"});
  const auto [lazy, full] = run_lazy_and_full(scene);
  REQUIRE_FALSE(lazy.failed);
  REQUIRE_FALSE(full.failed);
  CHECK(lazy.state_hash == full.state_hash);
  REQUIRE(full.summary.number("coal") > 0);
  MESSAGE("flights: " << full.summary.number("flights_total"));
  CHECK(full.summary.number("flights_total") >= 3);  // 5 in 0.6 s
  for (const char* key : {"flights_total", "flights_landing", "detach_theta_median_deg", "theta_B_median_deg", "impact_speed_median_m_s",
                          "com_angle_deg", "corotating_ball_fraction", "power_W_per_m", "mean_ball_speed_m_s", "cataracting_ball_fraction"}) {
    INFO(key);
    REQUIRE(full.summary.has(key));
    CHECK(same_bits(lazy.summary.number(key), full.summary.number(key)));
  }
  // The engine itself: the balls' entries current after every step, the coal's stale until completed.
  const Scene s = lab_with_coal(2);
  const Charge c = build_charge(s);
  DemEngine all(s, c), balls(s, c);
  const int nb = balls.frame().props->balls;
  REQUIRE(int(balls.frame().size()) > nb + int(kFrameTotalsBlock));  // coal beyond the balls' blocks
  for (int k = 1; k <= 600; ++k) {
    all.step();
    balls.step();
    const Frame &a = all.frame(), &b = balls.frame();
    if (k >= 3) REQUIRE(b.current == FrameParts::balls);
    REQUIRE(b.wall_contacts.size() == a.wall_contacts.size());
    for (int i = 0; i < nb; ++i) {
      REQUIRE(b.position_m[size_t(i)] == a.position_m[size_t(i)]);
      REQUIRE(b.velocity_m_s[size_t(i)] == a.velocity_m_s[size_t(i)]);
      REQUIRE(b.ball_wall_contacts[size_t(i)] == a.ball_wall_contacts[size_t(i)]);
    }
    balls.complete_frame(k % 200 == 0 ? FrameParts::all : FrameParts::balls);
    if (k % 200 == 0) {
      REQUIRE(b.current == FrameParts::all);
      REQUIRE(state_hash(b) == state_hash(a));
    }
  }
  stale_until_completed(balls, all, FrameParts::balls);
}
