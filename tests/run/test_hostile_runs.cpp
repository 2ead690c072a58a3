// Hostile but realistic use of a run's files (issue 39): checkpoints that are directories, FIFOs or carry
// wrong-typed header fields; temporary files given to a reader; output intervals far below the step; a
// frame of a turning charge early in the run as run.bed; a resume whose bed has gone; a full disk; two runs
// into one folder; temporary files of killed runs; Bond's power outside its range. Each row failed on the
// code before the fix.
#include <doctest/doctest.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "charge/charge.h"
#include "cli_helpers.h"
#include "io/checkpoint_file.h"
#include "io/frame_file.h"
#include "io/json_input.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "theory/empirical_power.h"
#include "util/error.h"

namespace fs = std::filesystem;
using namespace millsim;
using namespace millsim::test;

namespace {

const std::string& kLab = kLabScene;
/// A very short DEM run of the lab mill (settle 0.02 s, turn 0.02 s at full speed).
const std::string kShort = short_dem_run_args("0.02");
const std::vector<std::string> kShortSets = {"engine.kind=dem", "run.settle_s=0.02", "run.startup_s=0", "run.spinup_s=0", "run.duration_s=0.02"};

Scene short_scene(std::vector<std::string> extra = {}) {
  std::vector<std::string> sets = kShortSets;
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_scene(kLab, sets);
}

/// A run stopped at t = 0.01 s into dir, leaving its checkpoint.
void stopped_run(const std::string& dir, const std::string& extra = "") {
  const Result r = run("run " + kLab + kShort + extra + " --stop-at 0.01 --out " + dir);
  INFO(r.output);
  REQUIRE(r.status == 0);
  REQUIRE(fs::is_regular_file(dir + "/checkpoint.msc"));
}

/// A copy of a stopped run's folder.
std::string copy_run(const std::string& from, const std::string& to) {
  fs::remove_all(to);
  fs::copy(from, to, fs::copy_options::recursive);
  return to;
}

/// A process id that is not alive: a child that has exited and been reaped.
pid_t dead_pid() {
  const pid_t p = ::fork();
  if (p == 0) ::_exit(0);
  int st = 0;
  ::waitpid(p, &st, 0);
  return p;
}

std::vector<std::string> temporaries(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) out.push_back(e.path().string());
  return out;
}

}  // namespace

TEST_SUITE("hostile") {
  TEST_CASE("runfiles: --resume refuses a checkpoint.msc that is a directory or a FIFO at once, naming it (exit 2)") {
    const std::string D = temp_dir("rf_ckpt_kind");
    stopped_run(D + "/a");
    const std::string d = copy_run(D + "/a", D + "/dir");
    fs::remove(d + "/checkpoint.msc");
    fs::create_directory(d + "/checkpoint.msc");
    Result r = run_shell("timeout -s KILL 30 " + std::string(MILLSIM_BINARY) + " run --resume " + d);
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(has(r, d + "/checkpoint.msc"));
    CHECK(has(r, "directory"));
    const std::string f = copy_run(D + "/a", D + "/fifo");
    fs::remove(f + "/checkpoint.msc");
    REQUIRE(::mkfifo((f + "/checkpoint.msc").c_str(), 0644) == 0);
    r = run_shell("timeout -s KILL 30 " + std::string(MILLSIM_BINARY) + " run --resume " + f);
    INFO(r.output);
    CHECK(r.status == 2);  // not 137: killed by timeout while it blocked
    CHECK(has(r, "FIFO"));
    fs::remove_all(D);
  }

  TEST_CASE("runfiles: --resume refuses a header field of the wrong type (checksum recomputed), naming the file and the field") {
    const std::string D = temp_dir("rf_ckpt_types");
    stopped_run(D + "/a");
    struct Row {
      const char* key;
      nlohmann::json value;
    };
    const std::vector<Row> rows = {{"observers", "x"},   {"observers", nullptr},  {"wall_s", "x"},        {"resumed", 3},
                                   {"started_utc", 5},   {"time_s", nullptr},     {"format", "1"},        {"resumed", {1, 2}},
                                   {"scene_toml", 3},    {"step", -5},            {"engine", nullptr}};
    int i = 0;
    for (const Row& row : rows) {
      const std::string d = copy_run(D + "/a", D + "/m" + std::to_string(i++));
      Checkpoint c = read_checkpoint(d + "/checkpoint.msc");
      c.header[row.key] = row.value;
      write_checkpoint(d + "/checkpoint.msc", c);  // a valid checksum over the changed header
      const Result r = run("run --resume " + d);
      INFO(row.key << " = " << row.value.dump() << ": " << r.output);
      CHECK(r.status == 2);
      CHECK(has(r, d + "/checkpoint.msc"));
      CHECK(has(r, row.key));
    }
    fs::remove_all(D);
  }

  TEST_CASE("runfiles: every reader refuses a temporary file (NAME.tmp.<pid>), a directory and an oversized file") {
    const std::string D = temp_dir("rf_reader_rule");
    stopped_run(D + "/a", " --set outputs.frames_every_s=0.01");
    const std::string tmp_json = D + "/summary.json.tmp.12345";
    fs::copy_file(D + "/a/summary.json", tmp_json);
    CHECK_THROWS_AS(read_json_file(tmp_json, "a summary.json"), InputError);
    std::string frame;
    for (const auto& e : fs::directory_iterator(D + "/a/frames"))
      if (e.path().extension() == ".msf") frame = e.path().string();
    REQUIRE(!frame.empty());
    fs::copy_file(frame, D + "/frame.msf.tmp.12345");
    CHECK_THROWS_AS(read_frame_binary(D + "/frame.msf.tmp.12345"), InputError);
    fs::copy_file(D + "/a/checkpoint.msc", D + "/checkpoint.msc.tmp.12345");
    CHECK_THROWS_AS(read_checkpoint(D + "/checkpoint.msc.tmp.12345"), InputError);
    fs::create_directory(D + "/dir.msc");
    CHECK_THROWS_WITH_AS(read_checkpoint(D + "/dir.msc"), doctest::Contains("directory"), InputError);
    // A sparse 300 MiB summary.json: refused by its size before it is read.
    { std::ofstream(D + "/big.json") << "{}"; }
    fs::resize_file(D + "/big.json", std::uintmax_t(300) << 20);
    CHECK_THROWS_WITH_AS(read_json_file(D + "/big.json", "a summary.json"), doctest::Contains("bytes"), InputError);
    fs::remove_all(D);
  }

  TEST_CASE("runfiles: every output interval far below the step is refused at once (one clock rule), naming the key") {
    const std::string D = temp_dir("rf_intervals");
    for (const char* key : {"checkpoint_every_s", "frames_every_s", "timeseries_every_s"}) {
      for (const char* v : {"1e-300", "1e-7"}) {
        const Result r = run_shell("timeout -s KILL 20 " + std::string(MILLSIM_BINARY) + " run " + kLab + kShort + " --set outputs." + key + "=" + v +
                                   " --out " + D + "/r");
        INFO(key << " = " << v << ": " << r.output);
        CHECK(r.status == 2);  // not 137: killed by timeout while it spun
        CHECK(has(r, std::string("outputs.") + key));
        CHECK(has(r, "time step"));
      }
    }
    // Each key's allowed text (millsim keys) states the rule.
    const Result keys = run("keys");
    REQUIRE(keys.status == 0);
    for (const char* key : {"outputs.timeseries_every_s =", "outputs.checkpoint_every_s =", "outputs.frames_every_s =", "outputs.snapshots.every_s ="}) {
      const size_t at = keys.output.find(key);
      REQUIRE(at != std::string::npos);
      const size_t line2 = keys.output.find('\n', at) + 1;
      INFO(keys.output.substr(at, keys.output.find('\n', line2) - at));
      CHECK(keys.output.substr(line2, keys.output.find('\n', line2) - line2).find("time step") != std::string::npos);
    }
    fs::remove_all(D);
  }

  TEST_CASE("runfiles: a frame of a turning charge at t = 5 ms as run.bed continues at its time and drum angle; a frame of settling is refused") {
    const std::string D = temp_dir("rf_turning_bed");
    const Result a = run("run " + kLab + kShort + " --set outputs.frames_every_s=0.005 --set outputs.vtk=false --out " + D + "/a");
    INFO(a.output);
    REQUIRE(a.status == 0);
    std::string at5, settling;
    double angle5 = 0;
    for (const auto& e : fs::directory_iterator(D + "/a/frames")) {
      if (e.path().extension() != ".msf") continue;
      const StoredFrame f = read_frame_binary(e.path().string());
      if (std::abs(f.frame.time_s - 0.005) < 1e-4) at5 = e.path().string(), angle5 = f.frame.drum_angle_rad;
      if (std::abs(f.frame.time_s + 0.005) < 1e-4) settling = e.path().string();
    }
    REQUIRE(!at5.empty());
    REQUIRE(!settling.empty());
    REQUIRE(angle5 > 0);
    const Charge ch = build_charge(short_scene({"run.bed=" + at5}));
    REQUIRE(ch.turning.has_value());
    CHECK(ch.turning->time_s == doctest::Approx(0.005).epsilon(1e-3));
    CHECK(ch.turning->drum_angle_rad == angle5);
    CHECK_THROWS_WITH_AS(build_charge(short_scene({"run.bed=" + settling})), doctest::Contains("settling"), InputError);
    fs::remove_all(D);
  }

  TEST_CASE("runfiles: --resume needs no run.bed: the bed removed, or a relative one resumed from another directory") {
    const std::string D = temp_dir("rf_resume_bed");
    fs::create_directories(D + "/work");
    Result r = run("run " + kLab + kShort + " --set outputs.settled_bed=true --set run.duration_s=0 --out " + D + "/bed");
    INFO(r.output);
    REQUIRE(r.status == 0);
    fs::copy_file(D + "/bed/settled_bed.msf", D + "/work/bed.msf");
    fs::copy_file(D + "/bed/settled_bed.msf", D + "/gone.msf");
    // The uninterrupted run from the bed, for its state hash.
    r = run("run " + kLab + kShort + " --set run.bed=" + D + "/gone.msf --out " + D + "/whole");
    REQUIRE(r.status == 0);
    const std::string hash = nlohmann::json::parse(slurp(D + "/whole/summary.json")).at("state_hash").get<std::string>();
    // A relative run.bed, resumed from another working directory.
    r = run_shell("cd " + D + "/work && " + MILLSIM_BINARY + " run " + kLab + kShort + " --set run.bed=bed.msf --stop-at 0.01 --out b");
    INFO(r.output);
    REQUIRE(r.status == 0);
    r = run_shell("cd / && " + std::string(MILLSIM_BINARY) + " run --resume " + D + "/work/b --quiet");
    INFO(r.output);
    CHECK(r.status == 0);
    // The bed removed before the resume: the same end as the uninterrupted run.
    r = run("run " + kLab + kShort + " --set run.bed=" + D + "/gone.msf --stop-at 0.01 --out " + D + "/c");
    REQUIRE(r.status == 0);
    fs::remove(D + "/gone.msf");
    r = run("run --resume " + D + "/c --quiet");
    INFO(r.output);
    CHECK(r.status == 0);
    if (fs::exists(D + "/c/summary.json")) CHECK(nlohmann::json::parse(slurp(D + "/c/summary.json")).value("state_hash", "") == hash);
    fs::remove_all(D);
  }

  TEST_CASE("runfiles: a full disk names the reason (No space left on device), not 'run failed'") {
    const std::string D = temp_dir("rf_full_disk");
    fs::create_directories(D);
    if (::geteuid() != 0 || ::mount("tmpfs", D.c_str(), "tmpfs", 0, "size=200k") != 0) {
      MESSAGE("not root or no tmpfs: the full-disk row is skipped");
      return;
    }
    const Result r = run("run " + kLab + kShort + " --set outputs.frames_every_s=0.005 --out " + D + "/r");
    INFO(r.output);
    CHECK(r.status == 3);
    CHECK(has(r, "No space left on device"));
    CHECK(!has(r, "run failed"));
    CHECK(temporaries(D).empty());
    ::umount(D.c_str());
    fs::remove_all(D);
  }

  TEST_CASE("runfiles: a full disk under render and study --report-only names the reason; no picture is left cut short, no temporary") {
    const std::string D = temp_dir("rf_full_disk_report"), full = D + "/full";
    fs::create_directories(full);
    if (::geteuid() != 0 || ::mount("tmpfs", full.c_str(), "tmpfs", 0, "size=60k") != 0) {
      MESSAGE("not root or no tmpfs: the full-disk rows are skipped");
      return;
    }
    ::umount(full.c_str());
    // What a picture must be: a PNG's signature first and its IEND chunk last (gnuplot can exit 0 with one
    // cut short on a full disk).
    const auto whole_png = [](const std::string& path) {
      const std::string b = slurp(path);
      return b.size() > 20 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 && b.compare(b.size() - 8, 8, "IEND\xae\x42\x60\x82") == 0;
    };
    Result r = run("run " + kLab + kShort + " --set outputs.frames_every_s=0.01 --out " + D + "/r");
    REQUIRE(r.status == 0);
    SUBCASE("render") {
      REQUIRE(::mount("tmpfs", full.c_str(), "tmpfs", 0, "size=60k") == 0);
      r = run("render " + D + "/r/frames/frame_000001.msf --out " + full + "/p");
    }
    SUBCASE("study --report-only") {
      r = run("study " + kLab + kShort + " --out " + D + "/st");
      REQUIRE(r.status == 0);
      // A disk that holds the study's runs and shared bed with 120 kB to spare: too little for its report.
      REQUIRE(::mount("tmpfs", full.c_str(), "tmpfs", 0, "size=64m") == 0);
      fs::copy(D + "/st/runs", full + "/runs", fs::copy_options::recursive);
      fs::copy(D + "/st/beds", full + "/beds", fs::copy_options::recursive);
      struct statvfs v {};
      REQUIRE(::statvfs(full.c_str(), &v) == 0);
      const unsigned long long used_kb = (unsigned long long)(v.f_blocks - v.f_bfree) * v.f_frsize / 1024;
      REQUIRE(::mount("tmpfs", full.c_str(), "tmpfs", MS_REMOUNT, ("size=" + std::to_string(used_kb + 120) + "k").c_str()) == 0);
      r = run("study " + kLab + kShort + " --out " + full + " --report-only");
    }
    INFO(r.output);
    CHECK(r.status == 3);
    CHECK(has(r, "No space left on device"));
    CHECK(!has(r, "run failed"));
    CHECK(temporaries(full).empty());
    for (const auto& e : fs::recursive_directory_iterator(full))
      if (e.path().extension() == ".png") CHECK_MESSAGE(whole_png(e.path().string()), e.path().string() << " is cut short");
    ::umount(full.c_str());
    fs::remove_all(D);
  }

  TEST_CASE("runfiles: a second run into an --out another run holds is refused, naming the folder and the holder's pid") {
    const std::string D = temp_dir("rf_two_writers");
    const std::string M = MILLSIM_BINARY;
    // The first run settles for long; the second starts once the first has begun writing.
    const std::string script = "sh -c '" + M + " run " + kLab + " --engine dem --set run.settle_s=5 --quiet --out " + D +
                               " > /dev/null 2>&1 & pid=$!; for i in $(seq 300); do ls " + D + "/*.tmp.$pid > /dev/null 2>&1 && break; sleep 0.1; done; " +
                               M + " run " + kLab + kShort + " --out " + D + "; echo second=$? holder=$pid; kill -TERM $pid; wait $pid; echo first=$?'";
    const Result r = run_shell(script);
    INFO(r.output);
    CHECK(has(r, "second=2"));
    CHECK(has(r, "first=143"));
    const size_t h = r.output.find("holder=");
    REQUIRE(h != std::string::npos);
    const std::string pid = r.output.substr(h + 7, r.output.find_first_not_of("0123456789", h + 7) - h - 7);
    CHECK(has(r, "pid " + pid));
    CHECK(has(r, D));
    fs::remove_all(D);
  }

  TEST_CASE("runfiles: millsim's temporary files of dead processes are swept at the start of a run and of a resume; others are kept") {
    const std::string D = temp_dir("rf_stale_tmp");
    fs::create_directories(D + "/frames");
    const std::string dead = std::to_string(dead_pid()), alive = std::to_string(::getpid());
    // Another program's temporary of a dead pid (an --out of /tmp holds them) is not millsim's to remove.
    for (const std::string& f : std::vector<std::string>{"/timeseries.csv.millsim.tmp." + dead, "/frames/frame_000001.msf.millsim.tmp." + dead,
                                                         "/notes.millsim.tmp." + alive, "/keep.tmp.txt", "/other.csv.tmp." + dead, "/frames/x.millsim.tmp." + dead + "a"})
      std::ofstream(D + f) << "x";
    RunOptions o;
    o.out_dir = D;
    o.stop_at_s = 0.01;
    const Scene s = short_scene({"outputs.frames_every_s=0.01"});
    REQUIRE(run_scene(s, o).stopped);
    CHECK(!fs::exists(D + "/timeseries.csv.millsim.tmp." + dead));
    CHECK(!fs::exists(D + "/frames/frame_000001.msf.millsim.tmp." + dead));
    CHECK(fs::exists(D + "/notes.millsim.tmp." + alive));
    CHECK(fs::exists(D + "/keep.tmp.txt"));
    CHECK(fs::exists(D + "/other.csv.tmp." + dead));
    CHECK(fs::exists(D + "/frames/x.millsim.tmp." + dead + "a"));
    std::ofstream(D + "/profile.csv.millsim.tmp." + dead) << "x";
    RunOptions ro;
    ro.out_dir = D;
    ro.resume = D + "/checkpoint.msc";
    CHECK(!run_scene(s, ro).partial);
    CHECK(!fs::exists(D + "/profile.csv.millsim.tmp." + dead));
    fs::remove_all(D);
  }

  TEST_CASE("runfiles: Bond's power is absent (NaN, null in summary.json) outside its range, never negative") {
    for (double cs : {1.5, 5.0}) {
      const Scene s = load_scene(kLab, {"mill.speed_frac_critical=" + std::to_string(cs)});
      const double p = bond_power_kW(s);
      INFO("fraction of critical speed " << cs << ": " << p << " kW");
      CHECK(!(p < 0));
      CHECK(std::isnan(p));
    }
    const double ok = bond_power_kW(load_scene(kLab, {"mill.speed_frac_critical=0.75"}));
    CHECK(ok > 0);
    CHECK(std::isfinite(ok));
    // The run says so before it runs, and its report gives no Bond power (never silent, never negative).
    const std::string D = temp_dir("rf_supercritical");
    const Result r = run("run " + kLab + kShort + " --set mill.speed_frac_critical=1.5 --out " + D);
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(has(r, "warning: the drum turns at 1.50 of critical speed"));
    CHECK(has(r, "Bond: none"));
    const Result sub = run("run " + kLab + kShort + " --set mill.speed_frac_critical=0.75 --out " + D + "/b");
    CHECK(!has(sub, "critical speed:"));
    fs::remove_all(D);
  }
}
