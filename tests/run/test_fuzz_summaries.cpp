// A seeded mutation fuzz loop over what a sweep reads back from a run folder: a finished study run's
// summary.json and manifest.json, mutated, fed to the reuse decision (run/run_reuse.h, with the study's
// check of the files its report reads) and to the study's report reader (read_sweep_summaries as
// --report-only reads, study_case for a kept run). The decision must never throw; the readers may refuse
// with an InputError only. A failure names the seed and iteration and keeps the input.
//
// Environment (the knobs of tests/scene/test_fuzz.cpp):
//   MILLSIM_FUZZ_SEED        seed of the mutations (default 1)
//   MILLSIM_FUZZ_SECONDS     time per target (default 2.5 s; the two targets then take ~5 s)
//   MILLSIM_FUZZ_ITERATIONS  iterations per target instead of a time budget (exact reproduction)
#include <doctest/doctest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>

#include "cli_helpers.h"
#include "report/study_sweep.h"
#include "run/run_reuse.h"
#include "run/sweep.h"
#include "util/error.h"
#include "util/random.h"

namespace fs = std::filesystem;
using namespace millsim;
using namespace millsim::test;

namespace {

double env_number(const char* name, double def) {
  const char* v = std::getenv(name);
  return v && *v ? std::atof(v) : def;
}

const std::vector<std::string> kTokens = {"null", "true", "false", "0", "-1", "1e308", "\"no\"", "\"\"", "[]", "{}", "[1,2]", "9223372036854775807",
                                          "\"partial\": false, ", "\"resolved_scene_toml\": 5, ", "{\"se\": \"x\"}", ",", ":", "\"", "}", "]"};

/// One to four random edits: bit flips, random bytes, JSON tokens over a value or inserted, deletions, duplications.
std::string mutate(const std::string& in, Rng& rng) {
  std::string s = in;
  for (int e = 0, edits = 1 + int(rng.below(4)); e < edits; ++e) {
    const size_t pos = s.empty() ? 0 : size_t(rng.below(s.size()));
    switch (rng.below(6)) {
      case 0:
        if (!s.empty()) s[pos] = char(s[pos] ^ (1 << rng.below(8)));
        break;
      case 1:
        if (!s.empty()) s[pos] = char(rng.below(256));
        break;
      case 2:
        s.insert(pos, kTokens[size_t(rng.below(kTokens.size()))]);
        break;
      case 3:
        s.erase(pos, size_t(1 + rng.below(16)));
        break;
      case 4:
        if (pos < s.size()) s.insert(pos, s.substr(pos, size_t(1 + rng.below(64))));
        break;
      default: {
        // A value (after ": ") replaced by a token of another type.
        const size_t c = s.find(": ", pos);
        if (c == std::string::npos) break;
        const size_t end = s.find_first_of(",\n}", c + 2);
        s.replace(c + 2, (end == std::string::npos ? s.size() : end) - c - 2, kTokens[size_t(rng.below(kTokens.size()))]);
      }
    }
  }
  return s;
}

/// Feeds mutations of `seed` to `target` until the budget is spent; fails on anything but InputError.
long fuzz(const char* name, const std::string& seed_text, const std::function<void(const std::string&)>& target) {
  const auto seed = static_cast<std::uint64_t>(env_number("MILLSIM_FUZZ_SEED", 1));
  const long max_iterations = long(env_number("MILLSIM_FUZZ_ITERATIONS", 0));
  const double budget_s = env_number("MILLSIM_FUZZ_SECONDS", 2.5);
  Rng rng(seed * 1000003u + std::hash<std::string>{}(name));
  const auto t0 = std::chrono::steady_clock::now();
  long n = 0;
  std::string previous = seed_text;
  for (;; ++n) {
    if (max_iterations > 0 ? n >= max_iterations : std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= budget_s) break;
    const std::string input = mutate(rng.below(4) == 0 ? previous : seed_text, rng);
    try {
      target(input);
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      const std::string keep = (fs::temp_directory_path() / (std::string("millsim_fuzz_") + name + "_failure")).string();
      std::ofstream(keep, std::ios::binary) << input;
      FAIL(name << ": iteration " << n << " (MILLSIM_FUZZ_SEED=" << seed << ") threw a non-input error: " << e.what() << "; input kept in " << keep);
    }
    previous = input;
  }
  MESSAGE(std::string(name) << ": " << n << " inputs; MILLSIM_FUZZ_SEED=" << seed);
  return n;
}

/// A study of one short lab run into `dir` (in this process), its run returned as the study plans it.
SweepRun finished_study(const std::string& dir) {
  StudyRequest q;
  q.scene_paths = {MILLSIM_SCENES_DIR "/lab/lab_mill.toml"};
  q.dir = dir;
  q.engine = "dem";
  q.sets = {"run.settle_s=0.02", "run.startup_s=0", "run.spinup_s=0", "run.duration_s=0.02"};
  q.sweep.quiet = true;
  REQUIRE(run_study(q, in_process_launcher()) == 0);
  return plan_study(q, 1).front();
}

/// The decision on the folder as it now is (never a throw), then the report's reading of it.
void decide_and_read(const SweepRun& planned, const std::string& dir) {
  ReuseDecision d;
  try {
    d = decide_run_reuse(planned.out_dir, planned.scene, check_study_files);
  } catch (const std::exception& e) {
    throw std::logic_error(std::string("the reuse decision threw: ") + e.what());  // not even an InputError
  }
  std::vector<SweepRun> runs = {planned};
  if (d.reuse == RunReuse::Keep) {
    runs[0].summary = d.summary;
    study_case(runs[0], dir);
  }
  runs[0].summary.reset();
  read_sweep_summaries(runs, "study");  // --report-only's reading
  check_study_files(runs[0].out_dir, runs[0].scene, *runs[0].summary);
  study_case(runs[0], dir);
}

}  // namespace

TEST_SUITE("hostile") {
  TEST_CASE("fuzz: a mutated summary.json or manifest.json of a study run is kept, started over or refused, never a throw of another kind") {
    const std::string dir = temp_dir("fuzz_summaries");
    const SweepRun planned = finished_study(dir);
    const std::string summary = planned.out_dir + "/summary.json", manifest = planned.out_dir + "/manifest.json";
    const std::string summary_text = slurp(summary), manifest_text = slurp(manifest);
    REQUIRE(decide_run_reuse(planned.out_dir, planned.scene, check_study_files).reuse == RunReuse::Keep);
    const long a = fuzz("summary", summary_text, [&](const std::string& text) {
      std::ofstream(summary, std::ios::binary | std::ios::trunc) << text;
      decide_and_read(planned, dir);
    });
    std::ofstream(summary, std::ios::binary | std::ios::trunc) << summary_text;
    const long b = fuzz("manifest", manifest_text, [&](const std::string& text) {
      std::ofstream(manifest, std::ios::binary | std::ios::trunc) << text;
      decide_and_read(planned, dir);
    });
    CHECK(a > 50);
    CHECK(b > 50);
    fs::remove_all(dir);
  }
}
