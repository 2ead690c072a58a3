// A run's stages (run/run_plan.h, run/live_run.h): the plan refuses what it cannot run before an output
// directory exists, and orders the observers as the runner promises; the live run completes each frame to
// what its observers ask (Observer::reads), and asking less changes nothing of the run's results.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_helpers.h"
#include "observe/flight_feed.h"
#include "observe/health_monitor.h"
#include "observe/power_meter.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"

namespace fs = std::filesystem;
using namespace millsim;
using namespace millsim::test;

namespace {

const std::string kLab = MILLSIM_SCENES_DIR "/lab/lab_mill.toml";

/// The lab mill in the DEM, short, with a coal fill (so the balls are a part of the frame) and the given sets.
Scene short_lab(std::vector<std::string> extra = {}) {
  std::vector<std::string> sets = {"engine.kind=dem",        "engine.dem.threads=1",        "charge.coal.fill_pct=3", "charge.coal.radius_m=0.006",
                                   "run.settle_s=0.1",       "run.spinup_s=0.05",           "run.startup_s=0.05",     "run.duration_s=0.15",
                                   "outputs.tracker=false",  "outputs.shell_impacts=false", "outputs.profile=false"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_scene(kLab, sets);
}

/// Reads only what it is told on each step, and checks that the frame it is shown holds it.
struct Asks final : Observer {
  FrameParts reads(const Frame& f) const override {
    asked = f.step % 7 == 0 ? FrameParts::all : f.step % 3 == 0 ? FrameParts::balls : FrameParts::totals;
    return asked;
  }
  void observe(const Frame& f) override {
    ++steps;
    if (f.current < asked) ++short_frames;
    if (asked == FrameParts::all) ++whole;
  }
  void finish(Measurements&, bool) override {}
  mutable FrameParts asked = FrameParts::all;
  int steps = 0, short_frames = 0, whole = 0;
};

/// Reads every particle of every frame (Observer's default).
struct ReadsAll final : Observer {
  void observe(const Frame& f) override { short_frames += f.current != FrameParts::all; }
  void finish(Measurements&, bool) override {}
  int short_frames = 0;
};

}  // namespace

TEST_CASE("run plan: the observers in the order the runner promises, the health monitor first" * doctest::test_suite("checkpoint")) {
  const Scene s = short_lab({"outputs.tracker=true"});
  ReadsAll extra;
  RunOptions o;
  o.extra_observers = {&extra};
  const RunPlan plan(s, o);
  const auto& obs = plan.observers();
  REQUIRE(obs.size() >= 6);
  CHECK(dynamic_cast<const HealthMonitor*>(obs[0]) != nullptr);
  CHECK(dynamic_cast<const FlightFeed*>(obs[1]) != nullptr);
  CHECK(dynamic_cast<const PowerMeter*>(obs[2]) != nullptr);
  CHECK(obs.back() == &extra);
  CHECK(plan.context().flights == &dynamic_cast<const FlightFeed*>(obs[1])->tracker);
  CHECK(plan.checkpoint_path().empty());  // no output directory
  CHECK_FALSE(plan.can_checkpoint());
}

TEST_CASE("run plan: what it refuses, it refuses before the output directory exists" * doctest::test_suite("checkpoint")) {
  // Checkpoints asked for, with an observer that carries no state.
  {
    const std::string dir = temp_dir("plan_no_checkpoint");
    ReadsAll extra;
    RunOptions o;
    o.out_dir = dir;
    o.extra_observers = {&extra};
    CHECK_THROWS_WITH_AS(run_scene(short_lab({"outputs.checkpoint_every_s=0.05"}), o), doctest::Contains("outputs.checkpoint_every_s"), InputError);
    CHECK_FALSE(fs::exists(dir));
  }
  // A checkpoint of another scene (another seed), into a new directory.
  const std::string first = temp_dir("plan_first"), second = temp_dir("plan_second");
  RunOptions stop;
  stop.out_dir = first;
  stop.stop_at_s = 0.0;
  const RunOutcome stopped = run_scene(short_lab(), stop);
  REQUIRE(stopped.stopped);
  REQUIRE(fs::exists(stopped.checkpoint));
  RunOptions resume;
  resume.out_dir = second;
  resume.resume = stopped.checkpoint;
  CHECK_THROWS_WITH_AS(run_scene(short_lab({"run.seed=2"}), resume), doctest::Contains("another scene"), InputError);
  CHECK_FALSE(fs::exists(second));
  // The same scene resumes into it.
  const RunOutcome resumed = run_scene(short_lab(), resume);
  CHECK_FALSE(resumed.partial);
  CHECK(resumed.summary.number("resumed") == 1);
  fs::remove_all(first);
  fs::remove_all(second);
}

TEST_CASE("live run: each frame is completed to what its observers ask, and asking less changes no result" * doctest::test_suite("checkpoint")) {
  const Scene s = short_lab();
  Asks asks;
  ReadsAll all;
  RunOptions lazy, full;
  lazy.extra_observers = {&asks};
  full.extra_observers = {&all};
  const RunOutcome a = run_scene(s, lazy), b = run_scene(s, full);
  REQUIRE_FALSE(a.failed);
  REQUIRE_FALSE(b.failed);
  MESSAGE("steps " << asks.steps << ", of which the observer asked for the whole frame on " << asks.whole);
  CHECK(asks.steps > 100);
  CHECK(asks.whole >= asks.steps / 7);
  CHECK(asks.short_frames == 0);
  CHECK(all.short_frames == 0);
  CHECK(a.state_hash == b.state_hash);
  for (const char* key : {"power_W_per_m", "torque_Nm", "mean_ball_speed_m_s", "cataracting_ball_fraction", "overlap_ball_coal_p99_rel"}) {
    INFO(std::string(key));
    REQUIRE(b.summary.has(key));
    CHECK(a.summary.number(key) == b.summary.number(key));
  }
}
