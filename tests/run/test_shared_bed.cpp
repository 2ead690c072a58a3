// Settled and shared beds: a run writes the frame that ends settling; a run of the same mill, charge and
// seed starts from it at t = 0 (either engine), deterministically; a bed of another charge or mill is
// refused naming run.bed; a frame of a turning charge continues it from its time and drum angle; the
// shared bed's key ignores the engine and the outputs and nothing else that shapes the bed; crosscheck
// starts both engines from one bed.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "charge/charge.h"
#include "cli_helpers.h"
#include "io/frame_file.h"
#include "run/runner.h"
#include "run/shared_bed.h"
#include "scene/scene_loader.h"
#include "util/error.h"

namespace fs = std::filesystem;
using namespace millsim;
using namespace millsim::test;

namespace {
const std::string kLab = MILLSIM_SCENES_DIR "/lab/lab_mill.toml";
Scene lab(std::vector<std::string> extra) {
  std::vector<std::string> sets = {"run.settle_s=0.3", "run.duration_s=0.6", "run.startup_s=0.5"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_scene(kLab, sets);
}
RunOutcome run_in(const Scene& s, const std::string& dir, Observer* extra = nullptr) {
  RunOptions o;
  o.out_dir = dir;
  if (extra) o.extra_observers = {extra};
  return run_scene(s, o);
}
/// Keeps a run's first and last frames.
struct Ends final : Observer {
  void begin(const RunContext&, const Frame& f) override { first = f; }
  void observe(const Frame& f) override { last = f; }
  void finish(Measurements&, bool) override {}
  Frame first, last;
};
/// Each particle's distance between two frames of the same charge. m
std::vector<double> position_gaps(const Frame& a, const Frame& b) {
  std::vector<double> d;
  for (size_t i = 0; i < a.size(); ++i) d.push_back((a.position_m[i] - b.position_m[i]).norm());
  return d;
}
/// The charge of the lab scene with `sets` must be refused with a message naming run.bed and `needle`.
void check_bed_refused(const std::vector<std::string>& sets, const std::string& needle) {
  INFO(needle);
  try {
    build_charge(lab(sets));
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("run.bed") != std::string::npos);
    CHECK(std::string(e.what()).find(needle) != std::string::npos);
  }
}
}  // namespace

TEST_CASE("settled bed: written at the end of settling, and a run from it starts there at t = 0" * doctest::test_suite("checkpoint")) {
  const std::string d = temp_dir("bed_write");
  const RunOutcome first = run_in(lab({"engine.kind=dem", "outputs.settled_bed=true"}), d + "/a");
  REQUIRE(fs::exists(d + "/a/settled_bed.msf"));
  const StoredFrame bed = read_frame_binary(d + "/a/settled_bed.msf");
  CHECK(std::abs(bed.frame.time_s) <= 0.5 * bed.frame.dt_s);
  CHECK(bed.frame.drum_angle_rad == 0.0);  // the drum is still at rest
  const std::string set = "run.bed=" + d + "/a/settled_bed.msf";
  for (const char* engine : {"dem", "bullet"}) {
    INFO(engine);
    const Scene s = lab({std::string("engine.kind=") + engine, set});
    const Charge c = build_charge(s);
    REQUIRE(c.particles.size() == bed.frame.size());
    for (size_t i = 0; i < c.particles.size(); i += 37) {
      CHECK(c.particles[i].position_m == bed.frame.position_m[i]);
      CHECK(c.particles[i].velocity_m_s == bed.frame.velocity_m_s[i]);
    }
    const RunOutcome r1 = run_in(s, d + "/" + engine + "1"), r2 = run_in(s, d + "/" + engine + "2");
    CHECK(r1.state_hash == r2.state_hash);  // deterministic from the bed
    CHECK(r1.summary.number("simulated_s") == doctest::Approx(0.6).epsilon(0.01));  // no settling
    CHECK_FALSE(r1.summary.flag("partial"));
  }
  // The DEM run from the bed ends where the run that settled it would only by chance (the springs start
  // at zero); what must hold is its physics: same power within noise.
  const RunOutcome from_bed = run_in(lab({"engine.kind=dem", set, "run.duration_s=1.5"}), d + "/long_bed");
  const RunOutcome own = run_in(lab({"engine.kind=dem", "run.duration_s=1.5"}), d + "/long_own");
  const double se = std::hypot(from_bed.summary.se("power_W_per_m"), own.summary.se("power_W_per_m"));
  CHECK(std::abs(from_bed.summary.number("power_W_per_m") - own.summary.number("power_W_per_m")) < 3 * se);
  fs::remove_all(d);
}

TEST_CASE("settled bed: a bed of another charge or mill is refused, naming run.bed" * doctest::test_suite("checkpoint")) {
  const std::string d = temp_dir("bed_bad");
  run_in(lab({"engine.kind=dem", "outputs.settled_bed=true", "run.duration_s=0", "run.startup_s=0", "run.spinup_s=0"}), d);
  const std::string set = "run.bed=" + d + "/settled_bed.msf";
  check_bed_refused({set, "run.seed=99"}, "particle");  // another seed: other ball sizes
  check_bed_refused({set, "charge.ball_load_kg=100"}, "particles where");
  check_bed_refused({set, "mill.liner.lifters=0"}, "another mill");
  check_bed_refused({set, "run.bed=" + d + "/none.msf"}, "none.msf");  // the later run.bed wins
  fs::remove_all(d);
}

TEST_CASE("turning bed: a frame of a turning charge continues it from the frame's time and drum angle" * doctest::test_suite("checkpoint")) {
  // The lab mill turns from t = 0 (spin-up 0.5 s); frames every 0.25 s; the frame at t = 0.75 s is one of
  // the charge at full speed with its lifters 1.4 rad from where they started.
  const std::string d = temp_dir("bed_turning");
  for (const char* engine : {"dem", "bullet"}) {
    INFO(engine);
    const std::string kind = std::string("engine.kind=") + engine;
    run_in(lab({kind, "outputs.frames_every_s=0.25", "run.duration_s=0.8"}), d + "/" + engine);
    const StoredFrame at = read_frame_binary(d + "/" + engine + "/frames/frame_000004.msf");  // t = -0.25 (settling), 0, 0.25, 0.5, 0.75
    REQUIRE(at.frame.time_s == doctest::Approx(0.75).epsilon(1e-3));
    REQUIRE(at.frame.drum_angle_rad > 1.0);
    const double dt = at.frame.dt_s, t_end = at.frame.time_s + 20 * dt;
    const std::string set = "run.bed=" + d + "/" + engine + "/frames/frame_000004.msf", until = "run.duration_s=" + std::to_string(t_end);
    Ends cont, whole;
    const RunOutcome r = run_in(lab({kind, set, until}), d + "/" + engine + "_cont", &cont);
    run_in(lab({kind, until}), d + "/" + engine + "_whole", &whole);
    CHECK_FALSE(r.summary.flag("partial"));
    // The first frame is the bed's, at its time and drum angle and speed.
    CHECK(cont.first.time_s == at.frame.time_s);
    CHECK(cont.first.drum_angle_rad == at.frame.drum_angle_rad);
    CHECK(cont.first.drum_speed_rad_s == doctest::Approx(at.frame.drum_speed_rad_s));
    {
      const std::vector<double> g0 = position_gaps(cont.first, at.frame);
      CHECK(*std::max_element(g0.begin(), g0.end()) == 0.0);
    }
    // 20 steps on, the continued charge is where the uninterrupted run has it, to within the tangential
    // springs (DEM) or manifolds (Bullet) a frame does not carry, where a drum restarted at angle 0 would
    // drive its lifters through the charge.
    CHECK(cont.last.time_s == doctest::Approx(whole.last.time_s).epsilon(1e-9));
    CHECK(cont.last.drum_angle_rad == doctest::Approx(whole.last.drum_angle_rad).epsilon(1e-9));
    std::vector<double> gaps = position_gaps(cont.last, whole.last);
    const double gap = *std::max_element(gaps.begin(), gaps.end());
    std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
    const double typical = gaps[gaps.size() / 2];
    MESSAGE(std::string(engine) << ": position gap after 20 steps: median " << typical << " m, largest " << gap << " m");
    // Measured 2026-12-21: DEM median 0, largest 5.5e-5 m; Bullet (its contacts solved cold) median
    // 6.3e-5 m, largest 3.7e-3 m.
    const bool dem = std::string(engine) == "dem";
    CHECK(typical < (dem ? 1e-6 : 5e-4));
    CHECK(gap < (dem ? 1e-3 : 1e-2));
    CHECK(r.summary.number("simulated_s") == doctest::Approx(20 * dt).epsilon(1e-6));
  }
  // Refused, naming run.bed: a frame of settling, one at or after the run's end, one turning at another
  // speed (another spin-up), and the LIGGGHTS export of a turning bed.
  check_bed_refused({"run.bed=" + d + "/dem/frames/frame_000000.msf"}, "during settling");
  check_bed_refused({"run.bed=" + d + "/dem/frames/frame_000004.msf", "run.duration_s=0.7"}, "not before this run's end");
  check_bed_refused({"run.bed=" + d + "/dem/frames/frame_000002.msf", "run.spinup_s=0.2", "run.startup_s=0.5"}, "another run.spinup_s");
  const Result ex = run("export liggghts " + kLab + " --set run.settle_s=0.3 --set run.duration_s=1 --set run.bed=" + d +
                        "/dem/frames/frame_000004.msf --out " + d + "/lig");
  CHECK(ex.status != 0);
  CHECK(ex.output.find("a frame of a turning charge") != std::string::npos);
  CHECK_FALSE(fs::exists(d + "/lig"));
  fs::remove_all(d);
}

TEST_CASE("shared bed: one per mill, charge, contact laws and settling, whatever the engine and outputs" * doctest::test_suite("checkpoint")) {
  const Scene a = lab({"engine.kind=dem"}), b = lab({"engine.kind=bullet", "outputs.tracker=false", "engine.dt_s=0.001", "run.duration_s=2"});
  CHECK(bed_scene(a).resolved_toml == bed_scene(b).resolved_toml);
  CHECK(bed_scene(a).resolved_toml != bed_scene(lab({"run.seed=3"})).resolved_toml);
  CHECK(bed_scene(a).resolved_toml != bed_scene(lab({"run.settle_s=0.4"})).resolved_toml);
  CHECK(bed_scene(a).resolved_toml != bed_scene(lab({"contact.ball_ball.friction=0.1"})).resolved_toml);
  const std::string d = temp_dir("bed_shared");
  const SharedBed first = shared_bed(a, d), again = shared_bed(b, d);
  CHECK(first.made);
  CHECK_FALSE(again.made);
  CHECK(first.path == again.path);
  CHECK(fs::exists(first.path));
  fs::remove_all(d);
}

TEST_CASE("shared bed: crosscheck starts both engines from one bed, settled once" * doctest::test_suite("checkpoint")) {
  const std::string d = temp_dir("bed_cross");
  const Result r = run("crosscheck " + kLab + " --quiet --set run.settle_s=0.3 --set run.duration_s=1.0 --set run.startup_s=0.5 --out " + d);
  CHECK((r.status == 0 || r.status == 3 || r.status == 4));  // 3, 4: a metric outside its tolerance, or not resolved, in so short a run
  const auto mb = nlohmann::json::parse(slurp(d + "/bullet/manifest.json")), md = nlohmann::json::parse(slurp(d + "/dem/manifest.json"));
  const std::string tb = mb["resolved_scene_toml"], td = md["resolved_scene_toml"];
  const auto bed_of = [](const std::string& toml) {
    const auto at = toml.find("bed = '");
    return at == std::string::npos ? std::string() : toml.substr(at + 7, toml.find('\'', at + 7) - at - 7);
  };
  REQUIRE(!bed_of(tb).empty());
  CHECK(bed_of(tb) == bed_of(td));
  CHECK(fs::exists(bed_of(tb)));
  int beds = 0;
  for (const auto& e : fs::directory_iterator(d + "/beds")) beds += e.is_directory();
  CHECK(beds == 1);
  fs::remove_all(d);
}
