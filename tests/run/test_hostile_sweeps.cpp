// Hostile sweep folders: what an earlier invocation (or a user, a crash, a full disk) left in a study's or
// any sweep's folder must never abort the sweep or throw finished work away. Damaged run folders are
// started over and the progress line says why; a moved sweep folder keeps its finished runs and resumes
// its checkpoint; a damaged shared bed is settled again (and --restart settles it again); --report-only
// names what is missing. Lab mill, 0.02 s of settling and rotation (docs/hostile_input.md).
#include <doctest/doctest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>

#include "cli_helpers.h"
#include "io/checkpoint_file.h"
#include "io/frame_file.h"
#include "report/study_sweep.h"
#include "run/shared_bed.h"
#include "run/sweep.h"
#include "util/error.h"
#include "util/process_launcher.h"

namespace fs = std::filesystem;
using namespace millsim;
using namespace millsim::test;

namespace {

const std::string& kLab = kLabScene;
const std::vector<std::string> kShort = {"run.settle_s=0.02", "run.startup_s=0", "run.spinup_s=0", "run.duration_s=0.02"};
const std::string kShortArgs = " --engine dem --set run.settle_s=0.02 --set run.startup_s=0 --set run.spinup_s=0 --set run.duration_s=0.02";

SweepRun lab_run(const std::string& dir, const std::string& name) {
  std::vector<std::string> sets = kShort;
  sets.push_back("engine.kind=dem");
  return make_sweep_run(name, kLab, sets, dir + "/" + name);
}

nlohmann::json load_json(const std::string& path) { return nlohmann::json::parse(slurp(path)); }
void save_json(const std::string& path, const nlohmann::json& j) { std::ofstream(path, std::ios::trunc) << j.dump(1); }

/// What a finished run leaves (a real summary's layout, the manifest of its scene).
void leave_finished(const SweepRun& r) {
  fs::create_directories(r.out_dir);
  save_json(r.out_dir + "/manifest.json", {{"resolved_scene_toml", r.scene.resolved_toml}, {"scene_name", r.scene.name}});
  Measurements m;
  m.put_text("scene", r.scene.name);
  m.put_count("balls", 289);
  m.put_number("wall_s", 1.5);
  m.put_flag("partial", false);
  m.put_flag("interrupted", false);
  m.put_flag("failed", false);
  save_json(r.out_dir + "/summary.json", m.to_json());
}

/// Records the words of each started run's decision.
struct Recorder final : SweepProgress {
  std::mutex m;
  std::map<std::string, std::string> why;
  void started(const SweepRun& r, const std::string& w) override {
    std::lock_guard<std::mutex> lock(m);
    why[r.name] = w;
  }
  void kept(const SweepRun& r, const std::string& w) override { started(r, "kept: " + w); }
  void ended(const SweepRun&, bool, const std::string&) override {}
};

/// A stand-in launcher that leaves a finished run.
LaunchResult finish(const SweepRun& r) {
  leave_finished(r);
  LaunchResult out;
  out.status = 0;
  return out;
}

/// The study request of the short lab runs into `dir`.
StudyRequest short_study(const std::vector<std::string>& scenes, const std::string& dir) {
  StudyRequest q;
  q.scene_paths = scenes;
  q.dir = dir;
  q.engine = "dem";
  q.sets = kShort;
  q.sweep.quiet = true;
  q.sweep.beds_dir = dir + "/beds";
  return q;
}

/// The in-process runner, stopping the run named `stop` at t = 0.01 s with a checkpoint.
RunLauncher stopping_launcher(const std::string& stop) {
  return [stop](const SweepRun& j) {
    RunOptions ro;
    ro.out_dir = j.out_dir;
    if (j.reuse == RunReuse::Resume) ro.resume = join_path(j.out_dir, kCheckpointName);
    if (j.name == stop) ro.stop_at_s = 0.01;
    const RunOutcome r = run_scene(j.scene, ro);
    LaunchResult out;
    out.status = r.failed ? kExitRun : (r.partial ? kExitRun : 0);
    out.summary = r.summary;
    return out;
  };
}

}  // namespace

TEST_SUITE("hostile") {
  TEST_CASE("hostile sweep: a damaged run folder is started over and said why, never an abort (2 at once)") {
    struct Row {
      const char* name;
      std::function<void(const std::string&)> damage;
      const char* said;  // in the progress line's reason
    };
    const auto summary_entry = [](const char* key, nlohmann::json v) {
      return [key, v](const std::string& d) {
        auto j = load_json(d + "/summary.json");
        j[key] = v;
        save_json(d + "/summary.json", j);
      };
    };
    const auto replace_by_dir = [](const char* file) {
      return [file](const std::string& d) {
        fs::remove(d + "/" + file);
        fs::create_directories(d + "/" + file);
      };
    };
    const std::vector<Row> rows = {
        {"partial_no", summary_entry("partial", "no"), "partial"},
        {"partial_null", summary_entry("partial", nullptr), "partial"},
        {"partial_zero", summary_entry("partial", 0), "partial"},
        {"wrong_type_entry", summary_entry("balls", "many"), "balls: wrong type"},
        {"manifest_scene_number",
         [](const std::string& d) {
           auto j = load_json(d + "/manifest.json");
           j["resolved_scene_toml"] = 5;
           save_json(d + "/manifest.json", j);
         },
         "resolved_scene_toml"},
        {"summary_dir", replace_by_dir("summary.json"), "summary.json: is a directory, not a regular file"},
        {"manifest_dir", replace_by_dir("manifest.json"), "manifest.json: is a directory, not a regular file"},
        {"checkpoint_dir",
         [&](const std::string& d) {
           summary_entry("partial", true)(d);
           fs::create_directories(d + "/" + kCheckpointName);
         },
         "checkpoint.msc: is a directory, not a regular file"},
        {"checkpoint_scene_number",
         [&](const std::string& d) {
           summary_entry("partial", true)(d);
           write_checkpoint(d + "/" + kCheckpointName, Checkpoint{{{"scene_toml", 5}}, "state"});
         },
         "checkpoint names no scene"},
    };
    const std::string dir = temp_dir("hostile_damaged_runs");
    std::vector<SweepRun> runs;
    for (const auto& row : rows) {
      runs.push_back(lab_run(dir, row.name));
      leave_finished(runs.back());
      row.damage(runs.back().out_dir);
    }
    runs.push_back(lab_run(dir, "intact"));
    leave_finished(runs.back());
    SweepOptions o;
    o.jobs = 2;
    auto rec = std::make_shared<Recorder>();
    o.progress = rec;
    REQUIRE(run_sweep(runs, o, finish));
    for (size_t k = 0; k < rows.size(); ++k) {
      INFO(rows[k].name << ": " << rec->why[rows[k].name]);
      CHECK(runs[k].reuse == RunReuse::Start);
      CHECK(runs[k].launched);
      CHECK(rec->why[rows[k].name].find(rows[k].said) != std::string::npos);
    }
    CHECK(runs.back().reuse == RunReuse::Keep);  // the intact one is kept as it is
    read_sweep_summaries(runs, "test");
    fs::remove_all(dir);
  }

  TEST_CASE("hostile sweep: a summary.json that is a FIFO is not read (no hang): started over") {
    const std::string dir = temp_dir("hostile_fifo_run");
    std::vector<SweepRun> runs = {lab_run(dir, "fifo")};
    leave_finished(runs[0]);
    fs::remove(runs[0].out_dir + "/summary.json");
    REQUIRE(::mkfifo((runs[0].out_dir + "/summary.json").c_str(), 0600) == 0);
    auto rec = std::make_shared<Recorder>();
    SweepOptions o;
    o.progress = rec;
    REQUIRE(run_sweep(runs, o, finish));
    CHECK(runs[0].reuse == RunReuse::Start);
    CHECK(rec->why["fifo"].find("summary.json: is a FIFO (named pipe), not a regular file") != std::string::npos);
    fs::remove_all(dir);
  }

  TEST_CASE("hostile sweep: an exception of a run's launcher in a worker is thrown to the caller, the runs not started stay so") {
    const std::string dir = temp_dir("hostile_launcher_throws");
    std::vector<SweepRun> runs = {lab_run(dir, "a"), lab_run(dir, "b"), lab_run(dir, "c")};
    SweepOptions o;
    o.jobs = 2;
    o.quiet = true;
    std::atomic<int> calls{0};
    RunLauncher throws = [&](const SweepRun&) -> LaunchResult {
      ++calls;
      throw InputError("a launcher's bad input");
    };
    CHECK_THROWS_AS(run_sweep(runs, o, throws), InputError);
    CHECK(calls <= 2);
    fs::remove_all(dir);
  }

  TEST_CASE("hostile study (CLI): a partial of \"no\" and a wrong-typed entry are started over (exit 0, the reason said); --report-only then reads") {
    const std::string dir = temp_dir("hostile_study_cli");
    const std::string two = dir + "_scenes/lab_two.toml";
    fs::create_directories(fs::path(two).parent_path());
    fs::copy_file(kLab, two);
    const std::string cmd = "study " + kLab + " " + two + " --jobs 2 --out " + dir + kShortArgs;
    REQUIRE(run(cmd).status == 0);
    auto a = load_json(dir + "/runs/lab_mill/summary.json"), b = load_json(dir + "/runs/lab_two/summary.json");
    a["partial"] = "no";
    b["balls"] = "many";
    save_json(dir + "/runs/lab_mill/summary.json", a);
    save_json(dir + "/runs/lab_two/summary.json", b);
    const Result again = run(cmd);
    INFO(again.output);
    CHECK(again.status == 0);
    CHECK(again.output.find("partial") != std::string::npos);
    CHECK(again.output.find("balls: wrong type") != std::string::npos);
    const Result report = run(cmd + " --report-only");
    INFO(report.output);
    CHECK(report.status == 0);
    fs::remove_all(dir);
    fs::remove_all(fs::path(two).parent_path());
  }

  TEST_CASE("hostile study (CLI): a run's health stop is reported as that, left out of the report (exit 3), never as a failed figure; so under --report-only") {
    const std::string dir = temp_dir("hostile_study_health");
    const std::string cmd = "study " + kLab + " --jobs 1 --out " + dir + kShortArgs + " --set run.duration_s=0.05 --set run.max_overlap_rel=0.001";
    for (const std::string& extra : {std::string(), std::string(" --report-only")}) {
      const Result r = run(cmd + extra);
      INFO(extra << ": " << r.output);
      CHECK(r.status == 3);
      CHECK(r.output.find("stopped by a health check") != std::string::npos);
      CHECK(r.output.find("run.max_overlap_rel") != std::string::npos);
      CHECK(r.output.find("gnuplot failed") == std::string::npos);
      CHECK(r.output.find("did not finish") != std::string::npos);
    }
    CHECK(slurp(dir + "/report.md").find("stopped by a health check") != std::string::npos);
    fs::remove_all(dir);
  }

  TEST_CASE("hostile study: a moved study folder keeps its finished run and resumes its checkpoint, the resumed run finding its bed") {
    const std::string d1 = temp_dir("hostile_moved_a"), d2 = temp_dir("hostile_moved_b");
    const std::string two = d1 + "_scenes/lab_two.toml";
    fs::create_directories(fs::path(two).parent_path());
    fs::copy_file(kLab, two);
    // The first invocation: lab_mill finishes, lab_two stops at t = 0.01 s with a checkpoint.
    CHECK(run_study(short_study({kLab, two}, d1), stopping_launcher("lab_two")) == kExitRun);
    REQUIRE(fs::exists(d1 + "/runs/lab_two/" + kCheckpointName));
    const std::string kept_summary = slurp(d1 + "/runs/lab_mill/summary.json");
    fs::rename(d1, d2);  // the old folder is gone
    // The same study in the moved folder, with `millsim run` children as the command runs them.
    CHECK(run_study(short_study({kLab, two}, d2), child_process_launcher(launch_process, MILLSIM_BINARY)) == 0);
    CHECK(slurp(d2 + "/runs/lab_mill/summary.json") == kept_summary);  // kept, not run again
    const Measurements resumed = read_summary(d2 + "/runs/lab_two/summary.json");
    CHECK(resumed.count("resumed") == 1);
    CHECK_FALSE(resumed.flag("partial"));
    INFO(slurp(d2 + "/runs/lab_two.log"));
    CHECK_FALSE(fs::exists(d2 + "/runs/lab_two/" + kCheckpointName));
    fs::remove_all(d2);
    fs::remove_all(fs::path(two).parent_path());
  }

  TEST_CASE("hostile shared bed: a truncated, NaN or directory bed is settled again; --restart settles it again") {
    const std::string dir = temp_dir("hostile_beds");
    const SweepRun r = lab_run(dir, "r");
    const SharedBed first = shared_bed(r.scene, dir + "/beds");
    REQUIRE(first.made);
    const std::string good = slurp(first.path);
    const auto bed_is_good = [&](const SharedBed& b) {
      CHECK(b.made);
      CHECK(fs::is_regular_file(b.path));
      CHECK(slurp(b.path) == good);  // settled again: the DEM settling is deterministic
    };
    SUBCASE("truncated") {
      fs::resize_file(first.path, good.size() / 2);
      bed_is_good(shared_bed(r.scene, dir + "/beds"));
    }
    SUBCASE("NaN") {
      StoredFrame f = read_frame_binary(first.path);
      f.frame.position_m[3].x() = NAN;
      write_frame_binary(first.path, f.frame, f.engine, f.scene_name, f.scene_toml);
      bed_is_good(shared_bed(r.scene, dir + "/beds"));
    }
    SUBCASE("directory") {
      fs::remove(first.path);
      fs::create_directories(first.path);
      bed_is_good(shared_bed(r.scene, dir + "/beds"));
    }
    SUBCASE("--restart, over a readable bed of other positions") {
      StoredFrame f = read_frame_binary(first.path);
      f.frame.position_m[3].z() += 1e-4;
      write_frame_binary(first.path, f.frame, f.engine, f.scene_name, f.scene_toml);
      std::vector<SweepRun> runs = {lab_run(dir, "a"), lab_run(dir, "b")};
      SweepOptions o;
      o.quiet = true;
      o.restart = true;
      o.beds_dir = dir + "/beds";
      int settled_before = 0;
      REQUIRE(run_sweep(runs, o, [&](const SweepRun& j) {
        settled_before += slurp(j.scene.run.bed) == good;
        return finish(j);
      }));
      CHECK(settled_before == 2);  // both runs started from the bed settled again
    }
    fs::remove_all(dir);
  }

  TEST_CASE("hostile study --report-only: a missing summary is missing input naming the run (not a failed run); a missing ball_C.csv too (not gnuplot)") {
    const std::string dir = temp_dir("hostile_report_only");
    REQUIRE(run_study(short_study({kLab}, dir), stopping_launcher("")) == 0);
    StudyRequest q = short_study({kLab}, dir);
    q.report_only = true;
    REQUIRE(run_study(q) == 0);
    SUBCASE("summary.json deleted") {
      fs::remove(dir + "/runs/lab_mill/summary.json");
      try {
        run_study(q);
        FAIL("a study without its summary was written up");
      } catch (const InputError& e) {
        const std::string what = e.what();
        CHECK(what.find(dir + "/runs/lab_mill") != std::string::npos);
        CHECK(what.find("has not been run") != std::string::npos);
      }
    }
    SUBCASE("ball_C.csv deleted") {
      fs::remove(dir + "/runs/lab_mill/ball_C.csv");
      try {
        run_study(q);
        FAIL("a study without ball_C.csv was written up");
      } catch (const InputError& e) {
        CHECK(std::string(e.what()).find("ball_C.csv: cannot be read (No such file or directory)") != std::string::npos);
      }
    }
    fs::remove_all(dir);
  }

  TEST_CASE("hostile study: what is not there is said so: Bond above critical speed is none with the reason; no landing is no verdict") {
    const std::string dir = temp_dir("hostile_study_missing_values");
    StudyRequest q = short_study({kLab}, dir);
    q.sets.push_back("mill.speed_frac_critical=1.5");
    REQUIRE(run_study(q, stopping_launcher("")) == 0);  // the runs in this process
    const std::string md = slurp(dir + "/report.md");
    INFO(md);
    CHECK(md.find("| none |") != std::string::npos);  // the Bond kW cell
    CHECK(md.find("Bond kW none: Bond's formula holds below critical speed") != std::string::npos);
    // 0.02 s of turning: no flight lands, so there is no theta_B to put below the theory or not.
    CHECK(md.find("theta_B lies below the theory at every fill level: not judged (0 %: no theta_B (no landing))") != std::string::npos);
    CHECK(md.find("(not below)") == std::string::npos);
    fs::remove_all(dir);
  }
}
