// Settled and shared beds: a run writes the frame that ends settling; a run of the same mill, charge and
// seed starts from it at t = 0 (either engine), deterministically; a bed of another charge or mill is
// refused naming run.bed; the shared bed's key ignores the engine and the outputs and nothing else that
// shapes the bed; crosscheck starts both engines from one bed.
#include <doctest/doctest.h>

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
RunOutcome run_in(const Scene& s, const std::string& dir) {
  RunOptions o;
  o.out_dir = dir;
  return run_scene(s, o);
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
  const auto refused = [&](std::vector<std::string> extra, const std::string& needle) {
    extra.insert(extra.begin(), set);  // a later run.bed in `extra` wins
    INFO(needle);
    try {
      build_charge(lab(extra));
      FAIL("accepted");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find("run.bed") != std::string::npos);
      CHECK(std::string(e.what()).find(needle) != std::string::npos);
    }
  };
  refused({"run.seed=99"}, "particle");  // another seed: other ball sizes
  refused({"charge.ball_load_kg=100"}, "particles where");
  refused({"mill.liner.lifters=0"}, "another mill");
  refused({"run.bed=" + d + "/none.msf"}, "none.msf");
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
  CHECK((r.status == 0 || r.status == 3));  // 3: a metric outside its tolerance in so short a run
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
