// Sweeps (run/sweep.h) driven without starting millsim: a stand-in launcher records what the sweep asks
// for and writes what a run would leave. Launch order by cost, runs at once, what an earlier invocation's
// folder is worth (keep, resume, start over, --restart), the summaries read back, an interrupted run
// stopping the rest, the shared beds' keys, and the command lines and logs of the child-process launcher.
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_helpers.h"
#include "io/checkpoint_file.h"
#include "util/process_launcher.h"
#include "run/shared_bed.h"
#include "run/sweep.h"
#include "util/error.h"

namespace fs = std::filesystem;
using namespace millsim;
using namespace millsim::test;

namespace {

const std::string kLab = MILLSIM_SCENES_DIR "/lab/lab_mill.toml";

/// A run of the lab mill named `name` into dir/name.
SweepRun lab_run(const std::string& dir, const std::string& name, std::vector<std::string> sets = {}) {
  sets.push_back("run.duration_s=0.6");
  return make_sweep_run(name, kLab, sets, dir + "/" + name);
}

/// What a finished run leaves: its manifest (for `scene`) and a complete summary with this wall time.
void leave_finished(const SweepRun& r, double wall_s, const std::string& scene_toml = "") {
  fs::create_directories(r.out_dir);
  std::ofstream(r.out_dir + "/manifest.json") << nlohmann::json{{"resolved_scene_toml", scene_toml.empty() ? r.scene.resolved_toml : scene_toml}}.dump();
  std::ofstream(r.out_dir + "/summary.json") << nlohmann::json{{"partial", false}, {"wall_s", wall_s}, {"regime", r.name}}.dump();
}

/// A stand-in launcher: records each launch (name and reuse decision) and leaves a finished run.
struct FakeLauncher {
  std::mutex m;
  std::vector<std::pair<std::string, RunReuse>> launched;
  std::atomic<int> running{0}, most{0};
  int interrupt_at = -1;  ///< the launch (0-based) that reports an interrupt
  int fail_at = -1;       ///< the launch that exits 3
  int sleep_ms = 0;
  RunLauncher fn() {
    return [this](const SweepRun& r) {
      int k;
      {
        std::lock_guard<std::mutex> lock(m);
        k = int(launched.size());
        launched.emplace_back(r.name, r.reuse);
      }
      const int now = ++running;
      for (int seen = most; now > seen && !most.compare_exchange_weak(seen, now);) {
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(sleep_ms));
      --running;
      LaunchResult out;
      if (k == interrupt_at) {
        out.status = kExitInterrupted;
        out.interrupted = true;
        return out;
      }
      leave_finished(r, 10.0 + k);
      out.status = k == fail_at ? kExitRun : 0;
      return out;
    };
  }
  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& l : launched) n.push_back(l.first);
    return n;
  }
};

SweepOptions quiet_options(int jobs = 1) {
  SweepOptions o;
  o.jobs = jobs;
  o.quiet = true;
  return o;
}

}  // namespace

TEST_SUITE("sweep") {
  TEST_CASE("launch order: costliest first, ties in list order; one at a time launches in that order") {
    const std::string d = temp_dir("sweep_order");
    std::vector<SweepRun> runs = {lab_run(d, "a"), lab_run(d, "b"), lab_run(d, "c"), lab_run(d, "d")};
    const double costs[] = {1, 5, 5, 2};
    for (size_t k = 0; k < runs.size(); ++k) runs[k].cost = costs[k];
    CHECK(sweep_launch_order(runs) == std::vector<size_t>{1, 2, 3, 0});
    FakeLauncher fake;
    REQUIRE(run_sweep(runs, quiet_options(1), fake.fn()));
    CHECK(fake.names() == std::vector<std::string>{"b", "c", "d", "a"});
    for (const auto& r : runs) {
      CHECK(r.status == 0);
      CHECK(r.launched);
      CHECK(r.reuse == RunReuse::Start);
    }
    fs::remove_all(d);
  }

  TEST_CASE("the default cost is particles x simulated time: a longer run of the same mill costs more") {
    const std::string d = temp_dir("sweep_cost");
    const SweepRun short_run = lab_run(d, "s"), long_run = make_sweep_run("l", kLab, {"run.duration_s=2.4"}, d + "/l");
    CHECK(short_run.cost > 0);
    CHECK(long_run.cost == doctest::Approx(4 * short_run.cost));
  }

  TEST_CASE("jobs: at most that many runs at once, and all of them when there are enough runs") {
    const std::string d = temp_dir("sweep_jobs");
    for (int jobs : {1, 3}) {
      std::vector<SweepRun> runs;
      for (int k = 0; k < 6; ++k) runs.push_back(lab_run(d, "run" + std::to_string(10 * jobs + k) + "_"));
      FakeLauncher fake;
      fake.sleep_ms = 60;
      REQUIRE(run_sweep(runs, quiet_options(jobs), fake.fn()));
      CHECK(fake.launched.size() == 6);
      CHECK(fake.most == jobs);
    }
    fs::remove_all(d);
  }

  TEST_CASE("reuse: a finished run of the same scene is kept, a checkpointed one resumed, any other started over in a cleared folder") {
    const std::string d = temp_dir("sweep_reuse");
    std::vector<SweepRun> runs = {lab_run(d, "finished"), lab_run(d, "stopped"), lab_run(d, "other_scene"), lab_run(d, "new")};
    leave_finished(runs[0], 42.0);
    fs::create_directories(runs[1].out_dir);
    write_checkpoint(runs[1].out_dir + "/" + kCheckpointName, Checkpoint{{{"scene_toml", runs[1].scene.resolved_toml}}, "state"});
    leave_finished(runs[2], 7.0, "another scene");
    std::ofstream(runs[2].out_dir + "/stale.csv") << "left by the other scene's run\n";
    FakeLauncher fake;
    REQUIRE(run_sweep(runs, quiet_options(1), fake.fn()));
    CHECK(fake.names() == std::vector<std::string>{"stopped", "other_scene", "new"});
    CHECK(runs[0].reuse == RunReuse::Keep);
    CHECK(runs[0].status == 0);
    CHECK_FALSE(runs[0].launched);
    CHECK(runs[1].reuse == RunReuse::Resume);
    CHECK(fs::exists(runs[1].out_dir + "/" + kCheckpointName));  // a resumed run's folder is not cleared
    CHECK(runs[2].reuse == RunReuse::Start);
    CHECK_FALSE(fs::exists(runs[2].out_dir + "/stale.csv"));
    CHECK(runs[3].reuse == RunReuse::Start);

    // The wall time a run cost: the summary's when kept or resumed, this invocation's when started over.
    read_sweep_summaries(runs, "test");
    CHECK(run_wall_s(runs[0]) == doctest::Approx(42.0));
    CHECK(run_wall_s(runs[1]) == doctest::Approx(10.0));  // the stand-in's first launch wrote wall_s 10
    CHECK(run_wall_s(runs[2]) == doctest::Approx(runs[2].wall_s));
    CHECK(runs[2].wall_s < 5.0);

    // Invoked again: everything is kept, nothing launched.
    FakeLauncher again;
    REQUIRE(run_sweep(runs, quiet_options(2), again.fn()));
    CHECK(again.launched.empty());
    for (const auto& r : runs) CHECK(r.reuse == RunReuse::Keep);
    fs::remove_all(d);
  }

  TEST_CASE("--restart starts every run over; reuse off starts every run into its folder as it is") {
    const std::string d = temp_dir("sweep_restart");
    std::vector<SweepRun> runs = {lab_run(d, "a"), lab_run(d, "b")};
    for (const auto& r : runs) leave_finished(r, 1.0), std::ofstream(r.out_dir + "/mine.txt") << "x";
    SweepOptions keep_files = quiet_options(1);
    keep_files.reuse = false;
    FakeLauncher as_is;
    REQUIRE(run_sweep(runs, keep_files, as_is.fn()));
    CHECK(as_is.launched.size() == 2);
    CHECK(fs::exists(runs[0].out_dir + "/mine.txt"));
    SweepOptions restart = quiet_options(1);
    restart.restart = true;
    FakeLauncher fresh;
    REQUIRE(run_sweep(runs, restart, fresh.fn()));
    CHECK(fresh.launched.size() == 2);
    for (const auto& l : fresh.launched) CHECK(l.second == RunReuse::Start);
    CHECK_FALSE(fs::exists(runs[0].out_dir + "/mine.txt"));
    fs::remove_all(d);
  }

  TEST_CASE("an interrupted run stops the runs not yet started; a failure does so only with stop_on_failure") {
    const std::string d = temp_dir("sweep_stop");
    std::vector<SweepRun> runs = {lab_run(d, "a"), lab_run(d, "b"), lab_run(d, "c")};
    FakeLauncher fake;
    fake.interrupt_at = 1;
    CHECK_FALSE(run_sweep(runs, quiet_options(1), fake.fn()));
    CHECK(fake.names() == std::vector<std::string>{"a", "b"});
    CHECK(runs[1].status == kExitInterrupted);
    CHECK(runs[2].status == -1);
    CHECK_FALSE(runs[2].launched);

    std::vector<SweepRun> more = {lab_run(d, "x"), lab_run(d, "y"), lab_run(d, "z")};
    FakeLauncher failing;
    failing.fail_at = 0;
    CHECK(run_sweep(more, quiet_options(1), failing.fn()));
    CHECK(failing.launched.size() == 3);
    CHECK(more[0].status == kExitRun);
    SweepOptions strict = quiet_options(1);
    strict.restart = true;
    strict.stop_on_failure = true;
    FakeLauncher failing_again;
    failing_again.fail_at = 0;
    CHECK_FALSE(run_sweep(more, strict, failing_again.fn()));
    CHECK(failing_again.launched.size() == 1);
    fs::remove_all(d);
  }

  TEST_CASE("progress: a command's own lines for started, kept and ended runs, none when quiet") {
    struct Recorder final : SweepProgress {
      std::vector<std::string> lines;
      void started(const SweepRun& r, const std::string&) override { lines.push_back("start " + r.name); }
      void kept(const SweepRun& r, const std::string& why) override { lines.push_back("kept " + r.name + " " + why + " " + r.summary->text("regime")); }
      void ended(const SweepRun& r, bool interrupted, const std::string&) override {
        lines.push_back("end " + r.name + " " + std::to_string(r.status) + (interrupted ? " interrupted" : ""));
      }
    };
    const std::string d = temp_dir("sweep_progress");
    std::vector<SweepRun> runs = {lab_run(d, "a"), lab_run(d, "b")};
    leave_finished(runs[0], 1.0);
    auto rec = std::make_shared<Recorder>();
    SweepOptions o;
    o.progress = rec;
    FakeLauncher fake;
    REQUIRE(run_sweep(runs, o, fake.fn()));
    CHECK(rec->lines == std::vector<std::string>{"kept a finished before a", "start b", "end b 0"});
    rec->lines.clear();
    o.quiet = true;
    o.restart = true;
    FakeLauncher again;
    REQUIRE(run_sweep(runs, o, again.fn()));
    CHECK(again.launched.size() == 2);
    CHECK(rec->lines.empty());
    fs::remove_all(d);
  }

  TEST_CASE("summaries read back: from each run's folder, or as the launcher gave them; a missing one names the run and its log") {
    const std::string d = temp_dir("sweep_summaries");
    std::vector<SweepRun> runs = {lab_run(d, "a"), lab_run(d, "b")};
    RunLauncher launcher = [](const SweepRun& r) {
      LaunchResult out;
      out.status = 0;
      if (r.name == "a") leave_finished(r, 3.0);
      if (r.name == "b") {
        out.summary = Measurements();
        out.summary->put_text("regime", "in memory");
      }
      return out;
    };
    REQUIRE(run_sweep(runs, quiet_options(2), launcher));
    read_sweep_summaries(runs, "test");
    CHECK(runs[0].summary->text("regime") == "a");
    CHECK(runs[1].summary->text("regime") == "in memory");

    std::vector<SweepRun> none = {lab_run(d, "silent")};
    RunLauncher writes_nothing = [](const SweepRun&) {
      LaunchResult out;
      out.status = 3;
      return out;
    };
    REQUIRE(run_sweep(none, quiet_options(1), writes_nothing));
    try {
      read_sweep_summaries(none, "study");
      FAIL("a run without summary.json was read");
    } catch (const RunError& e) {
      const std::string what = e.what();
      CHECK(what.find("study run silent wrote no summary.json") != std::string::npos);
      CHECK(what.find("exit status 3") != std::string::npos);
      CHECK(what.find(none[0].out_dir + ".log") != std::string::npos);
    }
    fs::remove_all(d);
  }

  TEST_CASE("shared beds: one key per mill, charge and settling whatever the engine; a scene with its own bed or no settling keeps its sets") {
    const std::string d = temp_dir("sweep_beds");
    SweepRun bullet = lab_run(d, "bullet", {"engine.kind=bullet", "run.settle_s=0.02"}), dem = lab_run(d, "dem", {"engine.kind=dem", "run.settle_s=0.02"});
    const SweepRun seeded = lab_run(d, "seed", {"run.seed=3", "run.settle_s=0.02"});
    CHECK(shared_bed_key(bullet.scene) == shared_bed_key(dem.scene));
    CHECK(shared_bed_key(bullet.scene) != shared_bed_key(seeded.scene));
    // A bed already in beds_dir is used as it is (nothing settled): both engines get the same run.bed.
    const std::string bed = d + "/beds/" + shared_bed_key(bullet.scene) + "/settled_bed.msf";
    REQUIRE(shared_bed(bullet.scene, d + "/beds").made);
    const auto settled_at = fs::last_write_time(bed);
    // The bed is sound; a stand-in is no bed (settled again: the hostile tests of truncated, NaN, directory beds).
    CHECK(shared_bed_damage(bed, bullet.scene).empty());
    std::ofstream(d + "/stand-in.msf") << "stand-in";
    CHECK_FALSE(shared_bed_damage(d + "/stand-in.msf", bullet.scene).empty());
    REQUIRE(use_shared_bed(bullet, d + "/beds", true));
    CHECK(fs::last_write_time(bed) == settled_at);
    REQUIRE(use_shared_bed(dem, d + "/beds", true));
    CHECK(bullet.sets.back() == "run.bed=" + fs::absolute(bed).string());
    CHECK(bullet.sets.back() == dem.sets.back());
    CHECK(bullet.scene.run.bed == dem.scene.run.bed);
    CHECK_FALSE(bullet.scene.run.bed.empty());
    // Its scene now has a bed: asked again, nothing changes.
    const size_t n = bullet.sets.size();
    CHECK_FALSE(use_shared_bed(bullet, d + "/beds", true));
    CHECK(bullet.sets.size() == n);
    SweepRun unsettled = lab_run(d, "unsettled", {"run.settle_s=0"});
    CHECK_FALSE(use_shared_bed(unsettled, d + "/beds", true));
    fs::remove_all(d);
  }

  TEST_CASE("child-process launcher: millsim run with the overrides, or --resume; the log replaced or appended to; Ctrl-C shielded") {
    const std::string d = temp_dir("sweep_child");
    std::vector<ProcessSpec> seen;
    int exit_with = 0;
    const RunLauncher launch = child_process_launcher(
        [&](const ProcessSpec& p) {
          seen.push_back(p);
          ProcessResult r;
          r.exit_status = exit_with;
          return r;
        },
        "/opt/millsim");
    SweepRun r = lab_run(d, "a", {"outputs.vtk=false"});
    const LaunchResult started = launch(r);
    REQUIRE(seen.size() == 1);
    CHECK(seen[0].argv == std::vector<std::string>{"/opt/millsim", "run", kLab, "--quiet", "--out", r.out_dir, "--set", "outputs.vtk=false", "--set",
                                                   "run.duration_s=0.6"});
    CHECK(seen[0].log_path == r.out_dir + ".log");
    CHECK_FALSE(seen[0].append_log);
    CHECK(seen[0].not_after_stop);
    CHECK(started.status == 0);
    CHECK_FALSE(started.interrupted);
    r.reuse = RunReuse::Resume;
    exit_with = kExitTerminated;
    const LaunchResult resumed = launch(r);
    CHECK(seen[1].argv == std::vector<std::string>{"/opt/millsim", "run", "--resume", r.out_dir, "--quiet"});
    CHECK(seen[1].append_log);
    CHECK(resumed.interrupted);
    CHECK(resumed.log == r.out_dir + ".log");
  }

  TEST_CASE("process launcher: exit status, captured output, a log file replaced or appended to, a signal's death") {
    const std::string d = temp_dir("sweep_process");
    fs::create_directories(d);
    ProcessSpec p;
    p.argv = {"sh", "-c", "echo out; echo err >&2; exit 3"};
    p.capture = true;
    ProcessResult r = launch_process(p);
    CHECK(r.exit_status == 3);
    CHECK(r.output == "out\n");
    CHECK_FALSE(r.interrupted());
    p.capture = false;
    p.log_path = d + "/x.log";
    launch_process(p);
    p.append_log = true;
    p.env = {"MILLSIM_SWEEP_TEST=again"};
    p.argv = {"sh", "-c", "echo $MILLSIM_SWEEP_TEST"};
    CHECK(launch_process(p).exit_status == 0);
    CHECK(slurp(d + "/x.log") == "out\nerr\nagain\n");
    ProcessSpec killed;
    killed.argv = {"sh", "-c", "kill -TERM $$"};
    killed.not_after_stop = true;
    const ProcessResult k = launch_process(killed);
    CHECK(k.exit_status == -1);
    CHECK(k.term_signal == SIGTERM);
    CHECK(k.interrupted());
    ProcessSpec missing;
    missing.argv = {d + "/no_such_program"};
    CHECK_THROWS_AS(launch_process(missing), RunError);
    fs::remove_all(d);
  }
}
