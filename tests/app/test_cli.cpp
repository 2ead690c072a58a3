// The millsim program: exit statuses, messages, and that bad input writes nothing.
#include <doctest/doctest.h>

#include "cli_helpers.h"
#include "util/format.h"
#include "report/report_helpers.h"

#include <sys/wait.h>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

using namespace millsim::test;

TEST_SUITE("cli") {
  TEST_CASE("--help lists the commands; each command's --help lists its options with defaults") {
    Result r = run("--help");
    CHECK(r.status == 0);
    CHECK(r.output.find("theory") != std::string::npos);
    Result t = run("theory --help");
    CHECK(t.status == 0);
    CHECK(t.output.find("--fill") != std::string::npos);
    CHECK(t.output.find("(default: 0,5,10,15)") != std::string::npos);
  }

  TEST_CASE("every command's --help is clean: no empty or doubled default, units after a comma, not a stray '. px'") {
    for (const char* c : {"theory", "charge", "check", "keys", "run", "bench", "render", "study", "liners", "stability", "crosscheck", "convergence",
                          "calibrate", "export", "analyse", "estimate"}) {
      const Result h = run(std::string(c) + " --help");
      CAPTURE(c);
      CHECK(h.status == 0);
      // The help as one line, wrapping folded, so a default broken over two lines is seen whole.
      std::string flat;
      for (char ch : h.output) flat += (ch == '\n') ? ' ' : ch;
      flat = std::regex_replace(flat, std::regex(" +"), " ");
      INFO(flat);
      CHECK(flat.find("(default: \"\")") == std::string::npos);
      CHECK_FALSE(std::regex_search(flat, std::regex("\\(default:[^)]*\\) \\(default:")));
      CHECK_FALSE(std::regex_search(flat, std::regex("\\. (px|m|s|deg)\\b")));
    }
  }

  TEST_CASE("run on a terminal: the header line (engine, particles, dt) comes before the progress bar") {
    if (run_shell("command -v script").status != 0) {
      MESSAGE("no script(1) for a terminal: skipped");
      return;
    }
    const std::string dir = temp_dir("cli_header");
    const Result r = run_shell("script -qec '" + std::string(MILLSIM_BINARY) + " run " + std::string(MILLSIM_SCENES_DIR) +
                               "/lab/lab_mill.toml --engine dem --set run.settle_s=0.05 --set run.duration_s=2 --set run.startup_s=0 "
                               "--set run.spinup_s=0 --out " + dir + "' /dev/null");
    INFO(r.output);
    REQUIRE(r.status == 0);
    const size_t header = r.output.find("millsim run: lab_mill (dem, 289 balls, 0 coal, dt = "), bar = r.output.find("[");
    REQUIRE(header != std::string::npos);
    REQUIRE(bar != std::string::npos);
    CHECK(header < bar);
    fs::remove_all(dir);
  }

  TEST_CASE("theory writes the table and the figure") {
    const std::string dir = temp_dir("theory");
    Result r = run("theory " MILLSIM_SCENES_DIR "/paper/mill.toml --fill 0,5,10,15 --rounding paper --out " + dir);
    CHECK(r.status == 0);
    CHECK(r.output.find("331.7") != std::string::npos);
    CHECK(r.output.find("rounded to 0.01 as in the paper") != std::string::npos);
    // Units in every column name, the rounding as a column (no comment line).
    CHECK(slurp(dir + "/theory.csv")
              .rfind("fill_pct,bed_height_m,G_y_m,G_z_m,vG_y_m_s,vG_z_m_s,D_y_m,D_z_m,B_y_m,B_z_m,theta_B_deg,flight_time_s,impact_speed_m_s,"
                     "cos_alpha,cos_alpha_rounding\n",
                     0) == 0);
    CHECK(slurp(dir + "/theory.csv").find(",0.6000,paper\n") != std::string::npos);
    CHECK(fs::file_size(dir + "/fig3_theta_theory.png") > 1000);
    fs::remove_all(dir);
  }

  TEST_CASE("bad input: exit status 2, the message names the key, nothing written") {
    const std::string dir = temp_dir("bad");
    Result r = run("theory " MILLSIM_SCENES_DIR "/paper/mill.toml --set mill.speed_rpm=-3 --out " + dir);
    CHECK(r.status == 2);
    CHECK(r.output.find("mill.speed_rpm") != std::string::npos);
    CHECK_FALSE(fs::exists(dir));
    Result r2 = run("theory " MILLSIM_SCENES_DIR "/paper/mill.toml --fill 0,abc --out " + dir);
    CHECK(r2.status == 2);
    CHECK(r2.output.find("--fill") != std::string::npos);
    CHECK_FALSE(fs::exists(dir));
    Result r3 = run("theory /no/such/scene.toml --out " + dir);
    CHECK(r3.status == 2);
    CHECK_FALSE(fs::exists(dir));
    Result r4 = run("nosuchcommand");
    CHECK(r4.status == 2);
  }

  TEST_CASE("bad input to crosscheck, convergence and render --animation: exit 2, the option named, nothing written") {
    const std::string dir = temp_dir("bad2");
    Result r = run("crosscheck " MILLSIM_SCENES_DIR "/lab/lab_mill.toml --set engine.dt_s=0.01 --out " + dir);
    CHECK(r.status == 2);  // the DEM refuses a step above its stable limit before either engine runs
    CHECK(r.output.find("engine.dt_s") != std::string::npos);
    CHECK_FALSE(fs::exists(dir));
    Result m = run("crosscheck " MILLSIM_SCENES_DIR "/lab/lab_mill.toml --max-duration 8 --out " + dir);
    CHECK(m.status == 2);  // a cap on an extension not asked for
    CHECK(m.output.find("--max-duration: only with --extend-until-resolved") != std::string::npos);
    CHECK_FALSE(fs::exists(dir));
    Result s = run("crosscheck " MILLSIM_SCENES_DIR "/lab/lab_mill.toml --extend-until-resolved --max-duration 1 --out " + dir);
    CHECK(s.status == 2);  // shorter than the scene's run.duration_s (2 s)
    CHECK(s.output.find("--max-duration") != std::string::npos);
    CHECK_FALSE(fs::exists(dir));
    Result c = run("convergence " MILLSIM_SCENES_DIR "/lab/lab_mill.toml --engine chrono --out " + dir);
    CHECK(c.status == 2);
    CHECK(c.output.find("--engine") != std::string::npos);
    CHECK_FALSE(fs::exists(dir));
    Result a = run("render /no/such.msf --animation a.avi --out " + dir);
    CHECK(a.status == 2);
    CHECK_FALSE(fs::exists(dir));
  }

  TEST_CASE("render --animation exits 5 (a tool's failure) when the animation cannot be made: no encoder on the PATH, or one that fails") {
    const std::string dir = temp_dir("anim");
    Result r = run("run " MILLSIM_SCENES_DIR
                   "/lab/lab_mill.toml --set run.settle_s=0.2 --set run.duration_s=0.1 --set run.startup_s=0.1 "
                   "--set run.spinup_s=0.1 --set outputs.frames_every_s=0.1 --quiet --out " +
                   dir + "/run");
    REQUIRE(r.status == 0);
    const std::string frame = dir + "/run/frames/frame_000001.msf";
    REQUIRE(fs::exists(frame));
    const std::string frames = frame + " " + dir + "/run/frames/frame_000002.msf";
    Result one = run("render " + frame + " --animation a.mp4 --out " + dir + "/pics1");
    CHECK(one.status == 2);  // one frame is no animation: refused before anything is drawn
    CHECK(one.output.find("at least 2 frames") != std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/pics1"));
    Result a = run_shell("PATH=/nonexistent " + std::string(MILLSIM_BINARY) + " render " + frames + " --animation a.mp4 --out " + dir + "/pics");
    INFO(a.output);
    CHECK(a.status == 5);
    CHECK(a.output.find("millsim: tool failed: --animation") != std::string::npos);
    CHECK(a.output.find("install the Debian package ffmpeg") != std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/pics/a.mp4"));
    // An encoder that fails: its name, how it ended and its own message, never a raw wait status.
    fs::create_directories(dir + "/bin");
    std::ofstream(dir + "/bin/ffmpeg") << "#!/bin/sh\necho 'Unknown encoder libx264' >&2\nexit 1\n";
    fs::permissions(dir + "/bin/ffmpeg", fs::perms::owner_all);
    Result f = run_shell("PATH=" + dir + "/bin:/usr/bin:/bin " + std::string(MILLSIM_BINARY) + " render " + frames + " --animation b.mp4 --out " + dir +
                         "/pics2");
    INFO(f.output);
    CHECK(f.status == 5);
    CHECK(f.output.find("ffmpeg exited with status 1: Unknown encoder libx264") != std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/pics2/b.mp4"));
    for (const auto& e : fs::directory_iterator(dir + "/pics2")) CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
    fs::remove_all(dir);
  }
}

TEST_CASE("numbers for people: three significant digits, short exponents" * doctest::test_suite("cli")) {
  using millsim::format_significant;
  CHECK(format_significant(2.50002) == "2.50");
  CHECK(format_significant(0.890684) == "0.891");
  CHECK(format_significant(4.59601e6) == "4.60e6");
  CHECK(format_significant(1.10056e-05) == "1.10e-5");
  CHECK(format_significant(877.3) == "877");
  CHECK(format_significant(12345.0) == "12345");
  CHECK(format_significant(9.996) == "10.0");
  CHECK(format_significant(-0.0012345) == "-0.00123");
  CHECK(format_significant(0.0) == "0");
  CHECK(format_significant(std::nan("")) == "nan");
  CHECK(format_significant(2.22673, 4) == "2.227");
  // Wrapped angles never print as 360 after rounding.
  CHECK(millsim::wrap_rounded_deg(359.997, 2) == 0.0);
  CHECK(millsim::wrap_rounded_deg(359.994, 2) == doctest::Approx(359.99));
  CHECK(millsim::wrap_rounded_deg(-0.001, 2) == 0.0);
  CHECK(!std::signbit(millsim::wrap_rounded_deg(-0.001, 2)));
  CHECK(millsim::wrap_rounded_deg(-10.0, 1) == doctest::Approx(350.0));
}

TEST_CASE("run: console numbers at three significant digits, and timeseries.png beside timeseries.csv (gnuplot)" * doctest::test_suite("cli")) {
  const std::string dir = temp_dir("timeseries");
  Result r = run("run " MILLSIM_SCENES_DIR
                 "/lab/lab_mill.toml --set run.settle_s=0.2 --set run.duration_s=0.6 --set run.startup_s=0.3 --set run.spinup_s=0.1 --quiet --out " +
                 dir);
  INFO(r.output);
  REQUIRE(r.status == 0);
  // e.g. "simulated 0.801 s in 0.418 s wall (0.521 wall s per simulated s, 2.77e5 particle-steps/s)"
  CHECK(std::regex_search(r.output, std::regex(R"(\n  simulated 0\.80[0-9] s in [0-9.]{1,5} s wall \([0-9.]{1,5} wall s per simulated s, )"
                                               R"([1-9]\.[0-9]{2}e[0-9] particle-steps/s\)\n)")));
  CHECK(std::regex_search(r.output, std::regex(R"(\n  power [0-9.]{1,5} W/m, [0-9.]{1,5} kW for the full mill \(Bond: [0-9.]{1,5} kW\))")));
  const auto bal = r.output.find("torque balance error ");
  REQUIRE(bal != std::string::npos);
  const std::string err = r.output.substr(bal + 21, r.output.find('\n', bal) - bal - 21);
  CHECK(err.size() <= 8);  // e.g. "8.57e-5" or "0.00123", not "8.57123e-05"
  CHECK(err.find("e-0") == std::string::npos);
  CHECK(slurp(dir + "/timeseries.csv").rfind("t_s,drum_angle_deg,torque_Nm,slice_power_W,", 0) == 0);
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    CHECK(fs::file_size(dir + "/timeseries.png") > 5000);
    CHECK(fs::exists(dir + "/timeseries.gp"));
  }
  // Without gnuplot on the PATH the run still succeeds, with a note and no figure.
  Result q = run_shell("PATH=/nonexistent " + std::string(MILLSIM_BINARY) +
                       " run " MILLSIM_SCENES_DIR
                       "/lab/lab_mill.toml --set run.settle_s=0.1 --set run.duration_s=0.2 --set run.startup_s=0.1 --set run.spinup_s=0.1 "
                       "--quiet --out " +
                       dir + "/nognuplot");
  INFO(q.output);
  CHECK(q.status == 0);
  CHECK(q.output.find("timeseries.png skipped: gnuplot not found") != std::string::npos);
  CHECK(fs::exists(dir + "/nognuplot/timeseries.csv"));
  CHECK(!fs::exists(dir + "/nognuplot/timeseries.png"));
  fs::remove_all(dir);
}

TEST_CASE("a Ctrl-C that comes while a run draws its figure is not lost: the sweep stops at its next run (exit 130)" * doctest::test_suite("cli")) {
  // A gnuplot that, the first time, sends SIGINT to millsim (its parent: the launcher starts gnuplot itself),
  // and fails. Run through std::system, which ignores SIGINT while it waits, the signal would vanish and
  // the sweep would run to its end with exit 0.
  const std::string dir = temp_dir("sigint_plot");
  fs::create_directories(dir + "/bin");
  {
    std::ofstream g(dir + "/bin/gnuplot");
    g << "#!/bin/sh\nif [ ! -e '" << dir << "/sent' ]; then\n  : > '" << dir
      << "/sent'\n  kill -INT \"$PPID\"\nfi\nexit 1\n";
  }
  fs::permissions(dir + "/bin/gnuplot", fs::perms::owner_all);
  Result r = run_shell("PATH=" + dir + "/bin:$PATH " + std::string(MILLSIM_BINARY) + " convergence " MILLSIM_SCENES_DIR
                       "/lab/lab_mill.toml --engine bullet --quick --duration 0.3 --set run.settle_s=0.1 --set run.startup_s=0.2 "
                       "--set run.spinup_s=0.1 --quiet --out " + dir + "/conv");
  INFO(r.output);
  CHECK(r.status == 130);
  CHECK(r.output.find("convergence: interrupted; the run left a checkpoint") != std::string::npos);
  CHECK(fs::exists(dir + "/sent"));
  fs::remove_all(dir);
}

TEST_CASE("the README's test command is the one .ci/run runs" * doctest::test_suite("cli")) {
  const std::string root = std::string(MILLSIM_SCENES_DIR) + "/..";
  const std::string ci = slurp(root + "/.ci/run");
  const std::string readme = slurp(root + "/README.md");
  const auto pos = ci.find(".ci/install-deps &&");
  REQUIRE(pos != std::string::npos);
  const std::string cmd = ci.substr(pos, ci.find('\n', pos) - pos);
  CHECK(readme.find(cmd) != std::string::npos);
}

TEST_CASE("run: Ctrl-C ends the run cleanly, files written and marked partial (exit 130)" * doctest::test_suite("cli")) {
  const std::string dir = temp_dir("sigint");
  const std::string cmd = std::string("sh -c '") + MILLSIM_BINARY +
                          " run " MILLSIM_SCENES_DIR "/lab/lab_mill.toml --quiet --set run.duration_s=60 --out " + dir +
                          " > /dev/null 2>&1 & pid=$!; sleep 2; kill -INT $pid; wait $pid; echo $?'";
  Result r = run_shell(cmd);
  CHECK(r.output.find("130") != std::string::npos);
  const std::string summary = slurp(dir + "/summary.json");
  CHECK(summary.find("\"interrupted\": true") != std::string::npos);
  CHECK(summary.find("\"partial\": true") != std::string::npos);
  CHECK(fs::exists(dir + "/timeseries.csv"));
  CHECK(fs::exists(dir + "/manifest.json"));
  // The manifest names what built the program: a 40-digit commit (this is a git checkout), compiler, Bullet, host.
  const nlohmann::json m = nlohmann::json::parse(slurp(dir + "/manifest.json"));
  CHECK(m["git_commit"].get<std::string>().size() >= 40);
  CHECK(m["git_commit"].get<std::string>().find_first_not_of("0123456789abcdef") >= 40);
  CHECK(m["compiler"].get<std::string>().find("++") != std::string::npos);
  CHECK(m["bullet_version"].get<std::string>().find('.') != std::string::npos);
  CHECK(m["bullet_build"].get<std::string>().find("Debian 3.24") != std::string::npos);
  CHECK(!m["host"].get<std::string>().empty());
  // No temporary file is left behind.
  for (const auto& e : fs::directory_iterator(dir)) CHECK(e.path().string().find(".tmp.") == std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("run: a health failure stops the run with exit 3, naming step, particle and check" * doctest::test_suite("cli")) {
  const std::string dir = temp_dir("health");
  // A time step far too long for the lab mill: the first impacts overlap beyond the limit.
  Result r = run(std::string("run ") + MILLSIM_SCENES_DIR "/lab/lab_mill.toml --quiet --set engine.dt_s=0.02 --set run.duration_s=0.5 --out " + dir);
  CHECK(r.status == 3);
  CHECK(r.output.find("check '") != std::string::npos);
  CHECK(r.output.find("step ") != std::string::npos);
  CHECK(r.output.find("particle ") != std::string::npos);
  CHECK(slurp(dir + "/summary.json").find("\"failed\": true") != std::string::npos);
  fs::remove_all(dir);
}

/// The comma-separated cells of a CSV line (no quoting: bench.csv has none).
static std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> c;
  std::istringstream rs(line);
  for (std::string x; std::getline(rs, x, ',');) c.push_back(x);
  return c;
}

TEST_CASE("bench: --bullet-threads gives one Bullet row per variant, the domains named; a bad variant is refused" * doctest::test_suite("cli")) {
  const std::string dir = temp_dir("bench_bullet");
  const Result r = run("bench --engine bullet --cases scale-1k --bullet-threads 1,2 --settle 0.2 --measure 0.02 --quiet --out " + dir);
  REQUIRE_MESSAGE(r.status == 0, r.output);
  const std::string md = slurp(dir + "/bench.md");
  INFO(md);
  CHECK(md.find(" thr) | ") != std::string::npos);                   // the default row
  CHECK(md.find(" thr, 2 domains fixed) | ") != std::string::npos);  // the two-domain row
  // Every row has the header's cells: the two-domain row's policy once held a comma and shifted its row by one.
  const auto lines = millsim::test::lines_of(slurp(dir + "/bench.csv"));
  REQUIRE(lines.size() == 3);
  const size_t cells = csv_cells(lines[0]).size();
  CHECK(csv_cells(lines[1]).size() == cells);
  CHECK(csv_cells(lines[2]).size() == cells);
  CHECK(csv_cells(lines[2])[4] == "2 domains fixed");
  fs::remove_all(dir);
  const Result bad = run("bench --engine bullet --cases scale-1k --bullet-threads 0 --quiet --out " + dir);
  CHECK(bad.status == 2);
  CHECK(bad.output.find("--bullet-threads: '0' is not allowed") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/bench.csv"));
}

TEST_CASE("bench --vibration: each DEM row has a twin with the shell model, the same state, and its cost beside it" * doctest::test_suite("cli")) {
  const std::string dir = temp_dir("bench_vibration");
  const Result r = run("bench --engine dem --cases scale-1k --dem-threads 1 --vibration --set outputs.shell_impacts=true --settle 0.2 --measure 0.02 --quiet --out " + dir);
  REQUIRE_MESSAGE(r.status == 0, r.output);
  const auto lines = millsim::test::lines_of(slurp(dir + "/bench.csv"));
  REQUIRE(lines.size() == 3);
  const auto plain = csv_cells(lines[1]), shell = csv_cells(lines[2]);
  REQUIRE(plain.size() == 29);
  REQUIRE(shell.size() == 29);
  CHECK(plain[26] == "0");
  CHECK(shell[26] == "1");
  CHECK(plain[16] == shell[16]);  // the shell model only observes: the charge ends in the same state
  const std::string md = slurp(dir + "/bench.md");
  CHECK(md.find("dem (float64, 1 thr, fixed, shell vibration)") != std::string::npos);
  CHECK(md.find("- scale-1k, dem (1 thr): with the shell's vibration model ") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("bench --particle-fields: each DEM and Bullet row has a twin with the fields, the same state, and its cost beside it" *
          doctest::test_suite("cli")) {
  const std::string dir = temp_dir("bench_fields");
  const Result r = run("bench --engine bullet,dem --cases scale-1k --dem-threads 1 --particle-fields --settle 0.2 --measure 0.02 --quiet --out " + dir);
  REQUIRE_MESSAGE(r.status == 0, r.output);
  const auto lines = millsim::test::lines_of(slurp(dir + "/bench.csv"));
  REQUIRE(lines.size() == 5);
  // Rows: bullet, bullet with the fields, dem, dem with the fields (the engines in the plan's order).
  for (int row : {1, 3}) {
    const auto plain = csv_cells(lines[size_t(row)]), fields = csv_cells(lines[size_t(row + 1)]);
    REQUIRE(plain.size() == 29);
    REQUIRE(fields.size() == 29);
    CHECK(plain[27] == "0");
    CHECK(fields[27] == "1");
    CHECK(plain[16] == fields[16]);  // the fields change no trajectory
  }
  const std::string md = slurp(dir + "/bench.md");
  CHECK(md.find("dem (float64, 1 thr, fixed, particle fields)") != std::string::npos);
  CHECK(md.find("- scale-1k, dem (1 thr): with the particle fields ") != std::string::npos);
  CHECK(md.find("- scale-1k, bullet (1 thr): with the particle fields ") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("bench --stl-liner: each row has a twin on the case's liner read from its STL, and its cost beside it" * doctest::test_suite("cli")) {
  const std::string dir = temp_dir("bench_stl_liner");
  const Result r = run("bench --engine bullet,dem --cases scale-1k --dem-threads 1 --stl-liner --settle 0.2 --measure 0.02 --quiet --out " + dir);
  REQUIRE_MESSAGE(r.status == 0, r.output);
  CHECK(fs::file_size(dir + "/liners/scale-1k.stl") > 84);
  const auto lines = millsim::test::lines_of(slurp(dir + "/bench.csv"));
  REQUIRE(lines.size() == 5);
  // Rows: bullet, dem, then their twins on the STL liner.
  for (int row : {1, 2, 3, 4}) {
    const auto cells = csv_cells(lines[size_t(row)]);
    REQUIRE(cells.size() == 29);
    CHECK(cells[28] == (row >= 3 ? "1" : "0"));
  }
  const std::string md = slurp(dir + "/bench.md");
  CHECK(md.find("- scale-1k, dem (1 thr): with the liner as a mesh ") != std::string::npos);
  CHECK(md.find("- scale-1k, bullet (1 thr): with the liner as a mesh ") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("bench: a DEM row carries its contacts per particle and where its time went, part by part" * doctest::test_suite("cli")) {
  const std::string dir = temp_dir("bench");
  const Result r = run("bench --engine dem --cases scale-1k --dem-threads 1 --settle 0.2 --measure 0.02 --quiet --out " + dir);
  REQUIRE_MESSAGE(r.status == 0, r.output);
  std::istringstream csv(slurp(dir + "/bench.csv"));
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  CHECK(header.find(",contacts_per_particle,ns_per_contact_step,share_drift,share_rebuild,share_owner,share_partner,share_gather,share_serial,"
                    "share_observers") != std::string::npos);
  std::vector<std::string> cells;
  std::istringstream rs(row);
  for (std::string c; std::getline(rs, c, ',');) cells.push_back(c);
  REQUIRE(cells.size() == 29);
  CHECK(cells[26] == "0");  // no shell vibration model on this row
  CHECK(cells[27] == "0");  // nor particle fields
  CHECK(cells[28] == "0");  // nor the STL liner
  const double contacts = std::stod(cells[17]), ns = std::stod(cells[18]);
  INFO(row);
  // A settled ball bed: each ball touches a few neighbours and walls; a contact-step costs some ns.
  CHECK(contacts > 1.0);
  CHECK(contacts < 12.0);
  CHECK(ns > 1.0);
  double shares = 0;
  for (size_t k = 19; k < 26; ++k) {
    const double s = std::stod(cells[k]);
    CHECK(s >= 0);
    shares += s;
  }
  CHECK(shares == doctest::Approx(1.0).epsilon(0.01));
  CHECK(std::stod(cells[21]) > 0.2);  // the owner pass is the largest part of a ball bed's step
  CHECK(slurp(dir + "/bench.md").find("| contacts per particle | ns per contact-step | drift | rebuild | owner |") != std::string::npos);
  fs::remove_all(dir);
}
