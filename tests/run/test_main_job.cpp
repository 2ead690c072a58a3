// The README's main job, run as the README writes it: it must finish with status 0, every run complete.
// And the study's rule for a run that did not finish: named, left out of every table and fit, exit 3.
#include <doctest/doctest.h>

#include <filesystem>
#include <regex>

#include "cli_helpers.h"
#include "observe/measurements.h"
#include "io/json_input.h"

using namespace millsim::test;
namespace fs = std::filesystem;

namespace {

/// The main job's millsim command from the README's set-up section: what follows "./build/millsim " on the
/// line of the main job (the line that installs, builds and runs `millsim study`).
std::string readme_main_job() {
  const std::string readme = slurp(std::string(MILLSIM_SCENES_DIR) + "/../README.md");
  std::smatch m;
  const std::regex line(R"(\.ci/install-deps && cmake -S \. -B build && cmake --build build -j2 && \./build/millsim (study[^\n`]*))");
  REQUIRE(std::regex_search(readme, m, line));
  return m[1].str();
}

}  // namespace

TEST_CASE("the README's main job finishes with status 0 and no run stopped early" * doctest::test_suite("mainjob")) {
  const std::string job = readme_main_job();
  INFO("main job: millsim " << job);
  REQUIRE(job.find("--out out/study") != std::string::npos);
  // Run in a fresh directory so that out/study is new, as on a fresh clone.
  const std::string dir = temp_dir("main_job");
  fs::create_directories(dir);
  const Result r = run_shell("cd " + dir + " && " + MILLSIM_BINARY + " " + job);
  INFO(r.output);
  CHECK(r.status == 0);
  CHECK(r.output.find("did not finish") == std::string::npos);
  const std::string report = slurp(dir + "/out/study/report.md");
  CHECK(!report.empty());
  CHECK(report.find("Incomplete study") == std::string::npos);
  int runs = 0;
  for (const auto& e : fs::directory_iterator(dir + "/out/study/runs")) {
    if (!e.is_directory()) continue;
    const std::string path = (e.path() / "summary.json").string();
    const millsim::Measurements s = millsim::Measurements::from_json(millsim::read_json_file(path, "a run's summary"), path);
    INFO(path << ": " << s.text("failure"));
    CHECK_FALSE(s.flag("partial"));
    CHECK_FALSE(s.flag("failed"));
    ++runs;
  }
  CHECK(runs == 4);
  fs::remove_all(dir);
}

TEST_CASE("study: a run that stops early is named, left out of every table and fit, and the study exits 3" * doctest::test_suite("cli")) {
  // Two short lab fill levels; the second stops on a health check (an overlap bound no contact can meet).
  const std::string dir = temp_dir("study_partial");
  const std::string lab = MILLSIM_SCENES_DIR "/lab/lab_mill.toml";
  fs::create_directories(dir);
  const std::string a = dir + "/lab_a.toml", b = dir + "/lab_b.toml";
  {
    std::ofstream(a) << "include = \"" << lab << "\"\n[run]\nduration_s = 1.2\nstartup_s = 0.6\n";
    std::ofstream(b) << "include = \"" << lab << "\"\n[run]\nduration_s = 1.2\nstartup_s = 0.6\nmax_overlap_rel = 0.001\n[charge.coal]\nfill_pct = 5\nradius_m = 0.006\n";
  }
  const Result r = run("study " + a + " " + b + " --fidelity full --own-beds --quiet --out " + dir + "/study");
  INFO(r.output);
  CHECK(r.status == 3);
  CHECK(r.output.find("lab_b") != std::string::npos);
  CHECK(r.output.find("did not finish") != std::string::npos);
  const std::string report = slurp(dir + "/study/report.md");
  REQUIRE(!report.empty());
  const size_t head = report.find("Incomplete study");
  CHECK(head != std::string::npos);
  CHECK(report.find("lab_b") < report.find("## Findings"));
  // The tables hold the finished run only.
  const std::string table4 = slurp(dir + "/study/table4_dem.csv");
  int rows = 0;
  for (char ch : table4) rows += ch == '\n';
  CHECK(rows == 2);  // header and lab_a
  fs::remove_all(dir);
}
