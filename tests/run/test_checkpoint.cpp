// Checkpoint and restart: a DEM run stopped and resumed ends bit for bit as an uninterrupted run (state,
// every output file, every summary field but the wall times); the interval and end-of-settling
// checkpoints resume the same way; Bullet, which does not carry its contact manifolds, stays within the
// sampling noise; damaged, foreign and mismatched checkpoints are refused with the file named.
#include <doctest/doctest.h>

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "cli_helpers.h"
#include "report/report_helpers.h"
#include "io/checkpoint_file.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"

namespace fs = std::filesystem;
using namespace millsim;
using namespace millsim::test;

namespace {

const std::string kLab = MILLSIM_SCENES_DIR "/lab/lab_mill.toml";

/// The lab mill, short, with every checkpointed observer switched on (frames, tracker, profile, shell
/// impact map, shell sensor; on the DEM the elastic shell too: Bullet's step is too coarse for its modes).
Scene lab(const std::string& engine, std::vector<std::string> extra = {}) {
  std::vector<std::string> sets = {"engine.kind=" + engine,   "run.settle_s=0.3",           "run.duration_s=1.5",
                                   "run.startup_s=0.5",        "outputs.frames_every_s=0.25", "outputs.vtk=true",
                                   "outputs.shell_impacts=true", "outputs.shell_sensor=true"};
  if (engine == "dem")
    for (const char* v : {"outputs.vibration.enabled=true", "mill.shell.thickness_m=0.008", "mill.shell.liner_mass_kg_m2=60"}) sets.push_back(v);
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_scene(kLab, sets);
}

RunOutcome run_in(const Scene& s, const std::string& dir, double stop_at = NAN, const std::string& resume = "", std::vector<Observer*> extra = {}) {
  RunOptions o;
  o.out_dir = dir;
  o.stop_at_s = stop_at;
  o.resume = resume;
  o.extra_observers = std::move(extra);
  return run_scene(s, o);
}

/// Every file of directory a (recursively) has the same bytes in b, manifest.json and summary.json aside.
void check_same_files(const std::string& a, const std::string& b) {
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), a).string();
    if (rel == "manifest.json" || rel == "summary.json") continue;
    ++files;
    INFO("file " << rel);
    REQUIRE(fs::exists(fs::path(b) / rel));
    CHECK(slurp(e.path().string()) == slurp((fs::path(b) / rel).string()));
  }
  CHECK(files >= 8);  // timeseries, flights, ball_C, profile, impacts, sensor and vibration (DEM) files, frames
  CHECK(fs::exists(fs::path(b) / "frames" / "frames.pvd"));
}

/// Every summary field but the wall times and the resume count agree exactly.
void check_same_summary(const std::string& a, const std::string& b) {
  const auto ja = nlohmann::json::parse(slurp(a + "/summary.json")), jb = nlohmann::json::parse(slurp(b + "/summary.json"));
  int fields = 0;
  for (const auto& [k, v] : ja.items()) {
    if (k == "wall_s" || k == "wall_s_per_simulated_s" || k == "particle_steps_per_s" || k == "resumed" || k == "measurements") continue;
    INFO("field " << k);
    REQUIRE(jb.contains(k));
    CHECK(jb[k] == v);
    ++fields;
  }
  CHECK(fields > 40);
}

/// Copies DIR/checkpoint.msc aside each time a new one appears (the frame after it was written), so that
/// a test can resume from a checkpoint of the middle of a run that then went on to its end.
struct CheckpointGrabber final : Observer {
  std::string dir;
  std::vector<std::string> copies, reasons;
  fs::file_time_type last{};
  void observe(const Frame&) override {
    const std::string p = dir + "/" + kCheckpointName;
    std::error_code ec;
    const auto t = fs::last_write_time(p, ec);
    if (ec || t == last) return;
    last = t;
    const std::string copy = dir + "_ck" + std::to_string(copies.size());
    fs::copy_file(p, copy, fs::copy_options::overwrite_existing);
    copies.push_back(copy);
    reasons.push_back(read_checkpoint(copy).header.at("reason").get<std::string>());
  }
  void finish(Measurements&, bool) override {}
  bool checkpointable() const override { return true; }
  void save(StateWriter&) const override {}
  void resume(const RunContext&, const Frame&, StateReader&) override {}
};

}  // namespace

TEST_CASE("checkpoint: a DEM run stopped and resumed ends bit for bit as the uninterrupted run" * doctest::test_suite("checkpoint")) {
  const std::string a = temp_dir("ck_full"), b = temp_dir("ck_part");
  const Scene s = lab("dem");
  const RunOutcome full = run_in(s, a);
  CHECK_FALSE(full.partial);
  CHECK_FALSE(fs::exists(a + "/" + kCheckpointName));  // a finished run leaves none
  // Stopped in the statistics window, with flights, profile samples and sensor blocks under way.
  const RunOutcome part = run_in(s, b, 0.8);
  CHECK(part.stopped);
  REQUIRE(part.checkpoint == b + "/" + kCheckpointName);
  CHECK(part.state_hash != full.state_hash);
  const RunOutcome resumed = run_in(s, b, NAN, part.checkpoint);
  CHECK_FALSE(resumed.partial);
  CHECK(resumed.state_hash == full.state_hash);
  CHECK(resumed.summary.count("resumed") == 1);
  CHECK_FALSE(fs::exists(b + "/" + kCheckpointName));
  check_same_files(a, b);
  check_same_summary(a, b);
  // The wall time of the two segments adds up in the summary.
  CHECK(resumed.summary.number("wall_s") > 0);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("checkpoint: the same run stopped at the same time writes the same state bytes, both engines" * doctest::test_suite("checkpoint")) {
  // A struct's padding (a WallContact's after its wall kind, a Flight's after its bools) once carried whatever
  // the memory held, so two identical runs wrote checkpoints that differed in ~1 000 bytes.
  for (const char* engine : {"dem", "bullet"}) {
    INFO("engine " << engine);
    const Scene s = lab(engine);
    const std::string a = temp_dir(std::string("ck_same_a_") + engine), b = temp_dir(std::string("ck_same_b_") + engine);
    const RunOutcome ra = run_in(s, a, 0.8), rb = run_in(s, b, 0.8);
    REQUIRE(ra.stopped);
    REQUIRE(rb.stopped);
    CHECK(ra.state_hash == rb.state_hash);
    const Checkpoint ca = read_checkpoint(ra.checkpoint), cb = read_checkpoint(rb.checkpoint);
    CHECK(ca.state.size() == cb.state.size());
    size_t differ = 0;
    for (size_t i = 0; i < std::min(ca.state.size(), cb.state.size()); ++i) differ += ca.state[i] != cb.state[i];
    CHECK(differ == 0);
    fs::remove_all(a);
    fs::remove_all(b);
  }
}

TEST_CASE("checkpoint: interval and end-of-settling checkpoints resume to the same end" * doctest::test_suite("checkpoint")) {
  const std::string a = temp_dir("ck_every");
  const Scene s = lab("dem", {"outputs.checkpoint_every_s=0.5"});
  CheckpointGrabber grab;
  grab.dir = a;
  const RunOutcome full = run_in(s, a, NAN, "", {&grab});
  // Settling ends at t = 0; the interval's multiples 0.5 and 1.0 lie in the rotation (t = -0.3 .. 1.5 s).
  REQUIRE(grab.reasons.size() == 3);
  CHECK(grab.reasons[0] == "end of settling");
  CHECK(grab.reasons[1] == "interval");
  CHECK(read_checkpoint(grab.copies[0]).header.at("time_s").get<double>() == doctest::Approx(0).epsilon(1e-3));
  CHECK(read_checkpoint(grab.copies[2]).header.at("time_s").get<double>() == doctest::Approx(1.0).epsilon(1e-3));
  // As if the run had been killed after the checkpoint at 0 or 0.5 s: resume it in place.
  for (const std::string& ck : {grab.copies[0], grab.copies[1]}) {
    fs::copy_file(ck, a + "/" + kCheckpointName, fs::copy_options::overwrite_existing);
    CheckpointGrabber again;
    again.dir = a + "_again";
    const RunOutcome r = run_in(s, a, NAN, a + "/" + kCheckpointName, {&again});
    CHECK(r.state_hash == full.state_hash);
    for (const auto& c : again.copies) fs::remove(c);
  }
  for (const auto& c : grab.copies) fs::remove(c);
  fs::remove_all(a);
}

TEST_CASE("checkpoint: a resumed Bullet run stays within the sampling noise of the uninterrupted one" * doctest::test_suite("checkpoint")) {
  // Bullet's contact manifolds (warm-start impulses) are not carried, so the resumed run takes another
  // path through the chaotic charge; its observables must agree within their standard errors.
  const std::string a = temp_dir("ckb_full"), b = temp_dir("ckb_part");
  const Scene s = lab("bullet", {"run.duration_s=2.5", "outputs.shell_sensor=false", "outputs.frames_every_s=0"});
  const RunOutcome full = run_in(s, a);
  const RunOutcome part = run_in(s, b, 0.9);
  const RunOutcome resumed = run_in(s, b, NAN, part.checkpoint);
  CHECK_FALSE(resumed.partial);
  const auto m = nlohmann::json::parse(slurp(b + "/manifest.json"));
  CHECK(m["resume_not_carried"].get<std::string>().find("manifolds") != std::string::npos);
  for (const char* k : {"power_W_per_m", "theta_B_median_deg", "detach_theta_median_deg", "impact_speed_median_m_s"}) {
    const double x = full.summary.number(k), y = resumed.summary.number(k);
    const double se = std::hypot(full.summary.se(k), resumed.summary.se(k));
    INFO(k << ": uninterrupted " << x << ", resumed " << y << ", combined SE " << se);
    REQUIRE(se > 0);
    CHECK(std::abs(x - y) < 3 * se);
  }
  CHECK(full.summary.count("flights_landing") > 50);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("checkpoint: damaged, cut and foreign checkpoints are refused, naming the file" * doctest::test_suite("checkpoint")) {
  const std::string d = temp_dir("ck_bad");
  const Scene s = lab("dem", {"run.duration_s=0.2", "run.startup_s=0.1", "run.spinup_s=0.1", "outputs.shell_sensor=false", "outputs.vibration.enabled=false", "outputs.shell_impacts=false"});
  const RunOutcome part = run_in(s, d, -0.1);
  REQUIRE(!part.checkpoint.empty());
  const std::string good = slurp(part.checkpoint);
  const auto write = [&](const std::string& text) {
    std::ofstream(part.checkpoint, std::ios::binary) << text;
  };
  const auto refused = [&](const Scene& scene, const std::string& needle) {
    INFO("expecting: " << needle);
    try {
      run_in(scene, d, NAN, part.checkpoint);
      FAIL("accepted");
    } catch (const InputError& e) {
      const std::string w = e.what();
      CHECK(w.find(part.checkpoint) != std::string::npos);
      CHECK(w.find(needle) != std::string::npos);
    }
  };
  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 0x10;
  write(flipped);
  refused(s, "checksum");
  write(good.substr(0, good.size() / 3));
  refused(s, "truncated");
  write("hello");
  refused(s, "not a millsim checkpoint");
  write(good);
  refused(lab("dem", {"run.duration_s=0.2", "run.startup_s=0.1", "run.spinup_s=0.1", "outputs.shell_sensor=false", "outputs.vibration.enabled=false", "outputs.shell_impacts=false", "run.seed=12345"}), "another scene");
  refused(lab("dem", {"run.duration_s=0.2", "run.startup_s=0.1", "run.spinup_s=0.1", "outputs.shell_sensor=false", "outputs.vibration.enabled=false", "outputs.shell_impacts=false", "engine.kind=bullet"}), "another scene");
  // A record that does not fit: the observers' records of another run (same scene text is required, so
  // simulate it by cutting the state records short and fixing the checksum through the writer).
  Checkpoint c = read_checkpoint(part.checkpoint);
  c.state.resize(c.state.size() - 16);
  write_checkpoint(part.checkpoint, c);
  refused(s, "record");
  fs::remove_all(d);
}

TEST_CASE("checkpoint: millsim run --stop-at and --resume on the command line" * doctest::test_suite("checkpoint")) {
  const std::string a = temp_dir("ckcli_full"), b = temp_dir("ckcli_part");
  std::string sets = " --quiet --set engine.kind=dem --set run.settle_s=0.3 --set run.duration_s=0.6 --set run.startup_s=0.5";
#ifdef MILLSIM_HAVE_RENDER
  // The snapshotter (the one observer millsim run adds itself) resumes too: the same pictures.
  sets += " --set outputs.snapshots.every_s=0.2 --set outputs.snapshots.width_px=160 --set outputs.snapshots.height_px=120";
#endif
  REQUIRE(run("run " + kLab + sets + " --out " + a).status == 0);
  const Result stop = run("run " + kLab + sets + " --stop-at 0.2 --out " + b);
  REQUIRE(stop.status == 0);
  CHECK(stop.output.find("--resume " + b) != std::string::npos);
  // The checkpoint holds the scene: nothing else may be given beside --resume.
  const Result bad = run("run " + kLab + " --resume " + b);
  CHECK(bad.status == 2);
  CHECK(bad.output.find("no SCENE") != std::string::npos);
  const Result res = run("run --resume " + b + " --quiet");
  REQUIRE(res.status == 0);
  const auto ja = nlohmann::json::parse(slurp(a + "/summary.json")), jb = nlohmann::json::parse(slurp(b + "/summary.json"));
  CHECK(jb["state_hash"] == ja["state_hash"]);
  CHECK(jb["resumed"] == 1);
  CHECK(jb["partial"] == false);
  const auto m = nlohmann::json::parse(slurp(b + "/manifest.json"));
  CHECK(m["scene_path"].get<std::string>() == kLab);
  CHECK(m["resumed"].size() == 1);
#ifdef MILLSIM_HAVE_RENDER
  // The same pictures, no more and no fewer: the stopped and resumed run drew what the whole run drew.
  const auto pictures = [](const std::string& dir) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir + "/snapshots")) names.insert(e.path().filename().string());
    return names;
  };
  const std::set<std::string> drawn = pictures(a);
  CHECK(drawn.size() >= 4);  // every 0.2 s from t = -0.3 to 0.6 s
  CHECK(pictures(b) == drawn);
  for (const auto& name : drawn) {
    INFO(name);
    CHECK(slurp(a + "/snapshots/" + name) == slurp(b + "/snapshots/" + name));
  }
#endif
  const Result none = run("run --resume " + a);
  CHECK(none.status == 2);
  CHECK(none.output.find("checkpoint") != std::string::npos);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("checkpoint: an interrupted convergence sweep resumes, keeping its finished runs, to the same results" * doctest::test_suite("checkpoint")) {
  const std::string a = temp_dir("ckconv_full"), b = temp_dir("ckconv_part");
  const std::string cmd = std::string(MILLSIM_BINARY) + " convergence " + kLab +
                          " --engine dem --quick --duration 0.8 --set run.settle_s=0.3 --set run.startup_s=0.5 --out ";
  REQUIRE(run_shell(cmd + a + " > /dev/null 2>&1; echo $?").output.find('0') == 0);
  // Ctrl-C part-way (the sweep takes ~9 s here), once its first run has finished (a fixed delay failed on a
  // loaded machine, with no run finished yet): the running run leaves a checkpoint, the sweep exits 130.
  const Result stop = run_shell("sh -c '" + cmd + b + " > " + b + ".log 2>&1 & pid=$!; n=0; until ls " + b +
                                "/runs/*/summary.json >/dev/null 2>&1 || [ $n -ge 600 ]; do sleep 0.1; n=$((n+1)); done; sleep 0.3; kill -INT $pid; "
                                "wait $pid; echo $?'");
  CHECK(stop.output.find("130") != std::string::npos);
  bool checkpoint = false;
  for (const auto& e : fs::directory_iterator(b + "/runs")) checkpoint = checkpoint || fs::exists(e.path() / kCheckpointName);
  CHECK(checkpoint);
  const Result again = run_shell(cmd + b + " 2>&1");
  REQUIRE(again.status == 0);
  CHECK(again.output.find("kept (finished before") != std::string::npos);
  CHECK(again.output.find("(resumed)") != std::string::npos);
  // Every run ends in the state of the uninterrupted sweep's (the DEM engine resumes bit for bit).
  int runs = 0;
  for (const auto& e : fs::directory_iterator(a + "/runs")) {
    if (!e.is_directory()) continue;
    const std::string name = e.path().filename().string();
    INFO(name);
    const auto ja = nlohmann::json::parse(slurp((e.path() / "summary.json").string()));
    const auto jb = nlohmann::json::parse(slurp(b + "/runs/" + name + "/summary.json"));
    CHECK(jb["state_hash"] == ja["state_hash"]);
    CHECK(jb["power_W_per_m"] == ja["power_W_per_m"]);
    ++runs;
  }
  CHECK(runs == 6);
  // A third time everything is kept; --restart runs everything again.
  const Result third = run_shell(cmd + b + " 2>&1");
  CHECK(third.output.find("(resumed)") == std::string::npos);
  CHECK(third.output.find(" s wall\n") == std::string::npos);
  fs::remove_all(a);
  fs::remove_all(b);
  fs::remove(b + ".log");
}

TEST_CASE("study: the runs start costliest first (particles x simulated time), whatever the order of the scenes" * doctest::test_suite("checkpoint")) {
  const std::string d = temp_dir("ckorder");
  fs::create_directories(d + "/scenes");
  std::string lab = slurp(kLab);
  // Two copies of the lab mill, the lighter charge listed first.
  const std::string load = "ball_load_kg = 95.0";
  REQUIRE(lab.find(load) != std::string::npos);
  std::string light = lab;
  light.replace(light.find(load), load.size(), "ball_load_kg = 30.0");
  std::ofstream(d + "/scenes/a_light.toml") << light;
  std::ofstream(d + "/scenes/b_heavy.toml") << lab;
  const Result r = run_shell(std::string(MILLSIM_BINARY) + " study " + d + "/scenes/a_light.toml " + d + "/scenes/b_heavy.toml --jobs 1 --engine dem" +
                             " --set run.duration_s=0.6 --set run.settle_s=0.2 --own-beds --out " + d + "/out 2>&1");
  REQUIRE_MESSAGE(r.status == 0, r.output);
  const size_t heavy = r.output.find("run b_heavy ..."), light_at = r.output.find("run a_light ...");
  REQUIRE(heavy != std::string::npos);
  REQUIRE(light_at != std::string::npos);
  CHECK(heavy < light_at);
  fs::remove_all(d);
}

TEST_CASE("checkpoint: a study run again keeps its finished runs; another scene or --restart runs them again" * doctest::test_suite("checkpoint")) {
  const std::string d = temp_dir("ckstudy");
  const std::string cmd = std::string(MILLSIM_BINARY) + " study --scenes " + kLab + " --engine dem --set run.duration_s=1.0 --set run.settle_s=0.3 --out " + d;
  REQUIRE(run_shell(cmd + " 2>&1").status == 0);
  const std::string hash = nlohmann::json::parse(slurp(d + "/runs/lab_mill/summary.json"))["state_hash"];
  const Result kept = run_shell(cmd + " 2>&1");
  REQUIRE(kept.status == 0);
  CHECK(kept.output.find("lab_mill: kept (finished before") != std::string::npos);
  CHECK(fs::exists(d + "/report.md"));
  // The report says the run was kept, not that the study took this invocation's fraction of a second.
  const std::string report = slurp(d + "/report.md");
  CHECK(report.find("1 run(s) kept from an earlier invocation, 0 resumed") != std::string::npos);
  CHECK(report.find("study wall time") == std::string::npos);
  // A DEM study simulates the shell: the vibration peak's table, beside theta_B and the shell-impact peak.
  const std::string t5 = slurp(d + "/table5_vibration.csv");
  CHECK(t5.rfind("fill_pct,theta_theory_deg,theta_B_median_deg,theta_B_se_deg,theta_peak_shell_deg,", 0) == 0);
  CHECK(millsim::test::lines_of(t5).size() == 2);
  {  // both maps' widths with their errors and the fourth-moment peak: a value under every column
    const auto rows = millsim::test::lines_of(t5);
    CHECK(rows[0].find("theta_peak_vibration_width_se_deg,theta_peak_width_deg,theta_peak_width_se_deg") != std::string::npos);
    CHECK(rows[0].find("theta_peak_vibration4_width_se_deg") != std::string::npos);
    CHECK(std::count(rows[0].begin(), rows[0].end(), ',') == std::count(rows[1].begin(), rows[1].end(), ','));
  }
  CHECK(report.find("`table5_vibration.csv`") != std::string::npos);
  // Another scene (a changed --set) is not the run the folder holds: it starts over.
  const Result changed = run_shell(cmd + " --set run.seed=3 2>&1");
  CHECK(changed.output.find("kept") == std::string::npos);
  CHECK(nlohmann::json::parse(slurp(d + "/runs/lab_mill/summary.json"))["state_hash"] != hash);
  const Result restart = run_shell(cmd + " --set run.seed=3 --restart 2>&1");
  CHECK(restart.output.find("kept") == std::string::npos);
  CHECK(restart.output.find("run lab_mill ...") != std::string::npos);
  fs::remove_all(d);
}
