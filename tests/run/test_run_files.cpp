// A run into a folder that holds an earlier run's files (issue 38's rough edges: the old frames, pictures and
// timeseries.png sat beside the new summary, and the Python reader mixed them): a fresh run clears the files
// millsim run owns there and says so; other files are kept; a resumed run clears nothing.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_helpers.h"
#include "run/run_files.h"

namespace fs = std::filesystem;
using namespace millsim;
using namespace millsim::test;

namespace {

const std::string& kLab = kLabScene;
const std::string kShort = short_dem_run_args("0.03");
/// Every output a run can write, each on.
const std::string kEveryOutput =
    " --set outputs.frames_every_s=0.01 --set outputs.vtk=true --set outputs.tracker=true --set outputs.tracker_outer_layer=true"
    " --set outputs.profile=true --set outputs.shell_impacts=true --set outputs.shell_sensor=true --set outputs.collision_spectrum=true"
    " --set outputs.settled_bed=true --set outputs.vibration.enabled=true --set outputs.vibration.signal_s=0.01"
#ifdef MILLSIM_HAVE_RENDER
    " --set outputs.snapshots.every_s=0.01 --set outputs.snapshots.width_px=64 --set outputs.snapshots.height_px=48"
#endif
    "";

/// The files under `dir`, relative to it ('/'-separated), sorted.
std::vector<std::string> files_under(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.push_back(fs::relative(e.path(), dir).generic_string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("run files: the names millsim run owns in its folder, and no other" * doctest::test_suite("hostile")) {
  for (const char* f : {"summary.json", "manifest.json", "checkpoint.msc", "timeseries.csv", "timeseries.png", "timeseries.gp",
                        "timeseries.gp.log", "flights.csv", "frames/frame_000012.msf", "frames/drum_000012.vtp", "frames/frames.pvd",
                        "snapshots/frame_000003.png", "shell_vibration_psd.csv"})
    CHECK_MESSAGE(is_run_file(f), f);
  for (const char* f : {"notes.txt", "flights.csv.bak", "frames/notes.txt", "frames/frame_12.msf", "frames/sub/frame_000001.msf",
                        "../flights.csv", "snapshots/frame_000001.msf", "other/summary.json", "report.md", "fig5_charge_motion.png"})
    CHECK_MESSAGE(!is_run_file(f), f);
}

TEST_CASE("a fresh run into an earlier run's folder clears its files, keeps the user's, and says so" * doctest::test_suite("hostile")) {
  const std::string D = temp_dir("run_files");
  fs::create_directories(D);
  const Result a = run("run " + kLab + kShort + kEveryOutput + " --out " + D);
  INFO(a.output);
  REQUIRE(a.status == 0);
  // Every file the run wrote is one the clear knows: an output added without its name here fails this.
  const std::vector<std::string> written = files_under(D);
  for (const std::string& f : written) CHECK_MESSAGE(is_run_file(f), f << " is written by millsim run but not in run/run_files.cpp");
  REQUIRE(fs::exists(D + "/frames/frame_000001.msf"));
  REQUIRE(fs::exists(D + "/flights.csv"));
  REQUIRE(fs::exists(D + "/timeseries.png"));
  // The user's own files beside them.
  std::ofstream(D + "/notes.txt") << "mine\n";
  std::ofstream(D + "/frames/mine.txt") << "mine\n";

  // A second run with fewer outputs: nothing of the first may remain but the user's files.
  const Result b = run("run " + kLab + kShort + " --set outputs.tracker=false --set outputs.profile=false --out " + D);
  INFO(b.output);
  REQUIRE(b.status == 0);
  CHECK(has(b, D + ": cleared " + std::to_string(written.size()) + " files of an earlier run"));
  for (const std::string& f : files_under(D)) {
    if (f == "notes.txt" || f == "frames/mine.txt") continue;
    // What is left is the second run's: its summary, manifest, size classes, timeseries and picture.
    CHECK_MESSAGE((f == "summary.json" || f == "manifest.json" || f == "psd.csv" || f.rfind("timeseries", 0) == 0), f << " of the first run was left");
  }
  CHECK(fs::exists(D + "/notes.txt"));
  CHECK(fs::exists(D + "/frames/mine.txt"));
  CHECK_FALSE(fs::exists(D + "/flights.csv"));
  CHECK_FALSE(fs::exists(D + "/frames/frame_000000.msf"));
  CHECK_FALSE(fs::exists(D + "/snapshots"));  // emptied and removed (when the first run drew any)

  // A third run into the folder the second left: its files are cleared as well, the frames/ folder stays (mine.txt).
  const Result c = run("run " + kLab + kShort + " --out " + D);
  CHECK(c.status == 0);
  CHECK(has(c, ": cleared "));
  fs::remove_all(D);
}

TEST_CASE("a resumed run clears nothing of its folder, and a fresh run over a checkpoint says it removed it" * doctest::test_suite("hostile")) {
  const std::string D = temp_dir("run_files_resume");
  const Result s = run("run " + kLab + kShort + " --set outputs.frames_every_s=0.005 --stop-at 0.01 --out " + D);
  INFO(s.output);
  REQUIRE(s.status == 0);
  REQUIRE(fs::exists(D + "/checkpoint.msc"));
  REQUIRE(fs::exists(D + "/frames/frame_000001.msf"));
  const Result r = run("run --resume " + D + " --quiet");
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_FALSE(has(r, "cleared"));
  CHECK(fs::exists(D + "/frames/frame_000001.msf"));  // written before the stop, kept by the resume

  const Result s2 = run("run " + kLab + kShort + " --stop-at 0.01 --out " + D);
  REQUIRE(s2.status == 0);
  const Result f = run("run " + kLab + kShort + " --out " + D);
  INFO(f.output);
  CHECK(f.status == 0);
  CHECK(has(f, "its checkpoint.msc among them"));
  fs::remove_all(D);
}
