// The launcher's working directory and PATH lookup (util/process_launcher.h), which gnuplot and the animation
// tools are started with: the child runs in ProcessSpec::cwd, a relative log path is taken from it, and
// find_on_path finds what a shell would run. (Exit status, capture, logs and signals: tests/run/test_sweep.cpp.)
#include <doctest/doctest.h>

#include <sys/mount.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_helpers.h"
#include "util/plot.h"
#include "util/error.h"
#include "util/process_launcher.h"

namespace fs = std::filesystem;
using namespace millsim;

TEST_CASE("process launcher: the child runs in its working directory, and a relative log is written there" * doctest::test_suite("sweep")) {
  const std::string dir = millsim::test::temp_dir("launcher_cwd");
  fs::create_directories(dir);
  ProcessSpec pwd;
  pwd.argv = {"sh", "-c", "pwd"};
  pwd.cwd = dir;
  pwd.capture = true;
  const ProcessResult r = launch_process(pwd);
  CHECK(r.exit_status == 0);
  CHECK(fs::equivalent(r.output.substr(0, r.output.find('\n')), dir));
  ProcessSpec echo;
  echo.argv = {"sh", "-c", "echo written here"};
  echo.cwd = dir;
  echo.log_path = "child.log";
  CHECK(launch_process(echo).exit_status == 0);
  CHECK(millsim::test::slurp(dir + "/child.log") == "written here\n");
  CHECK_FALSE(fs::exists("child.log"));
  fs::remove_all(dir);
}

TEST_CASE("process launcher: find_on_path finds an executable on PATH and nothing for a missing one" * doctest::test_suite("sweep")) {
  const std::string sh = find_on_path("sh");
  REQUIRE_FALSE(sh.empty());
  CHECK(fs::path(sh).filename() == "sh");
  CHECK(find_on_path("millsim-no-such-tool-7f3a").empty());
}

TEST_CASE("plot: gnuplot draws in the figure's folder and leaves the picture, its script and no log" * doctest::test_suite("sweep")) {
  if (!gnuplot_available()) {
    MESSAGE("gnuplot not on PATH: skipped");
    return;
  }
  const std::string dir = millsim::test::temp_dir("launcher_plot");
  fs::create_directories(dir);
  run_gnuplot(dir, "line.png", gnuplot_png_terminal(200, 150) + "set output outfile\nplot x with lines notitle\n");
  CHECK(fs::file_size(dir + "/line.png") > 100);
  CHECK(fs::exists(dir + "/line.gp"));
  CHECK_FALSE(fs::exists(dir + "/line.gp.log"));
  CHECK_FALSE(fs::exists(dir + "/line.png.tmp.png"));
  // A script gnuplot refuses: the error names the log, which is kept, and no picture is left.
  CHECK_THROWS_AS(run_gnuplot(dir, "bad.png", "this is not gnuplot\n"), ToolError);
  CHECK(fs::exists(dir + "/bad.gp.log"));
  CHECK_FALSE(fs::exists(dir + "/bad.png"));
  fs::remove_all(dir);
}

TEST_CASE("plot: a picture gnuplot cuts short on a full disk (its exit status 0) is removed and reported, never kept" * doctest::test_suite("sweep")) {
  if (!gnuplot_available()) {
    MESSAGE("gnuplot not on PATH: skipped");
    return;
  }
  const std::string dir = millsim::test::temp_dir("launcher_plot_full");
  fs::create_directories(dir);
  if (::geteuid() != 0 || ::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=64k") != 0) {
    MESSAGE("not root or no tmpfs: skipped");
    fs::remove_all(dir);
    return;
  }
  // A filler leaves 12 kB: room for the script, not for a 1000 x 900 picture of noise (some 100 kB).
  std::ofstream(dir + "/filler", std::ios::binary) << std::string(52 * 1024, 'x');
  const std::string script = gnuplot_png_terminal(1000, 900) + "set output outfile\nset samples 2000\nplot '+' using 1:(rand(0)) with points notitle\n";
  try {
    run_gnuplot(dir, "noise.png", script);
    FAIL("a picture on a full disk was kept: " << fs::file_size(dir + "/noise.png") << " bytes");
  } catch (const OutputError& e) {
    CHECK(std::string(e.what()).find("cut short") != std::string::npos);
  } catch (const RunError& e) {
    MESSAGE("gnuplot itself failed here (its exit status): " << e.what());  // the other path, also no picture
  }
  CHECK_FALSE(fs::exists(dir + "/noise.png"));
  for (const auto& e : fs::directory_iterator(dir)) CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
  ::umount(dir.c_str());
  fs::remove_all(dir);
}
