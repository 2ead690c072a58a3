// A seeded mutation fuzz loop over the resume reader: a checkpoint of a short lab-mill run, mutated (flipped
// and random bytes, truncations, duplications; header fields replaced by values of every JSON type with the
// checksum recomputed; state bytes changed with the checksum recomputed), fed to what `millsim run
// --resume DIR` does before its first step: read the checkpoint and its scene, build and match the plan,
// restore the engine and every observer. Every input must be taken up or refused with an InputError; any
// other exception fails the test with the seed and iteration that reproduce it.
//
// Environment (as tests/scene/test_fuzz.cpp): MILLSIM_FUZZ_SEED (default 1), MILLSIM_FUZZ_CHECKPOINT_SECONDS
// (default 5 s), MILLSIM_FUZZ_ITERATIONS (iterations instead of a time budget).
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_helpers.h"
#include "io/checkpoint_file.h"
#include "run/live_run.h"
#include "run/run_plan.h"
#include "run/run_resume.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"
#include "util/random.h"

using namespace millsim;
namespace fs = std::filesystem;

namespace {

double env_number(const char* name, double def) {
  const char* v = std::getenv(name);
  return v && *v ? std::atof(v) : def;
}

/// Values of every JSON type and edge, for header fields.
const std::vector<nlohmann::json> kValues = {nullptr, true, false, 0, -1, 1, 1e308, -1e308, 1e-300, 4294967296LL, -9223372036854775807LL - 1,
                                             18446744073709551615ULL, "", "x", "1", nlohmann::json::array(), nlohmann::json::array({1, 2}),
                                             nlohmann::json::object(), nlohmann::json::object({{"a", 1}}), nlohmann::json::array({nlohmann::json::object()})};

/// Raw edits of the file's bytes: flips, random bytes, truncation, deletion, duplication.
std::string mutate_bytes(std::string s, Rng& rng) {
  const int edits = 1 + int(rng.below(3));
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const size_t pos = size_t(rng.below(s.size()));
    switch (rng.below(5)) {
      case 0:
        s[pos] = char(s[pos] ^ (1 << rng.below(8)));
        break;
      case 1:
        s[pos] = char(rng.below(256));
        break;
      case 2:
        s.resize(pos);
        break;
      case 3:
        s.erase(pos, size_t(1 + rng.below(64)));
        break;
      default:
        s.insert(pos, s.substr(pos, size_t(1 + rng.below(64))));
    }
  }
  return s;
}

/// A header field replaced, removed or added, or a resumed[] entry changed; the checksum stays valid.
void mutate_header(Checkpoint& c, Rng& rng) {
  std::vector<std::string> keys;
  for (const auto& [k, v] : c.header.items()) keys.push_back(k);
  const std::string key = keys[size_t(rng.below(keys.size()))];
  switch (rng.below(4)) {
    case 0:
      c.header.erase(key);
      break;
    case 1:
      c.header["resumed"] = nlohmann::json::array({{{"from_time_s", kValues[size_t(rng.below(kValues.size()))]}}});
      break;
    case 2:
      if (c.header[key].is_string() && !c.header[key].get<std::string>().empty()) {
        std::string t = c.header[key].get<std::string>();
        t[size_t(rng.below(t.size()))] = char(32 + rng.below(95));
        c.header[key] = t;
        break;
      }
      [[fallthrough]];
    default:
      c.header[key] = kValues[size_t(rng.below(kValues.size()))];
  }
}

/// Bytes of the state records changed; the checksum stays valid.
void mutate_state(Checkpoint& c, Rng& rng) {
  if (c.state.empty()) return;
  const int edits = 1 + int(rng.below(3));
  for (int e = 0; e < edits; ++e) {
    const size_t pos = size_t(rng.below(c.state.size()));
    if (rng.below(4) == 0)
      c.state.resize(pos);
    else
      c.state[pos] = char(rng.below(256));
    if (c.state.empty()) return;
  }
}

/// What `millsim run --resume DIR` does before its first step.
void resume_reader(const std::string& dir) {
  RunOptions ro;
  ro.out_dir = dir;
  ro.resume = dir + "/" + kCheckpointName;
  const Scene scene = scene_of_checkpoint(ro.resume);
  RunPlan plan(scene, ro);
  LiveRun run(plan);
}

}  // namespace

TEST_SUITE("hostile") {
  TEST_CASE("fuzz: the resume reader takes up or refuses every mutated checkpoint (bytes, header fields, state records)") {
    const std::string D = millsim::test::temp_dir("fuzz_checkpoint");
    RunOptions o;
    o.out_dir = D + "/base";
    o.stop_at_s = 0.01;
    const Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {"engine.kind=dem", "run.settle_s=0.02", "run.startup_s=0", "run.spinup_s=0",
                                                                        "run.duration_s=0.02", "outputs.frames_every_s=0.01"});
    REQUIRE(run_scene(s, o).stopped);
    const std::string base = millsim::test::slurp(o.out_dir + "/" + kCheckpointName);
    const Checkpoint good = read_checkpoint(o.out_dir + "/" + kCheckpointName);
    REQUIRE(base.size() > 100);
    const std::string dir = D + "/f", path = dir + "/" + kCheckpointName;
    fs::copy(o.out_dir, dir, fs::copy_options::recursive);
    CHECK_NOTHROW(resume_reader(dir));  // the unmutated checkpoint is taken up

    const auto seed = static_cast<std::uint64_t>(env_number("MILLSIM_FUZZ_SEED", 1));
    const long max_iterations = long(env_number("MILLSIM_FUZZ_ITERATIONS", 0));
    const double budget_s = env_number("MILLSIM_FUZZ_CHECKPOINT_SECONDS", 5);
    Rng rng(seed * 1000003u + 39);
    long iterations = 0, accepted = 0, refused = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (;;) {
      if (max_iterations > 0 ? iterations >= max_iterations : std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= budget_s) break;
      // A third each: raw bytes (the checksum refuses almost all), header fields, state records.
      const int mode = int(rng.below(3));
      if (mode == 0) {
        std::ofstream(path, std::ios::binary | std::ios::trunc) << mutate_bytes(base, rng);
      } else {
        Checkpoint c = good;
        if (mode == 1)
          mutate_header(c, rng);
        else
          mutate_state(c, rng);
        write_checkpoint(path, c);
      }
      try {
        resume_reader(dir);
        ++accepted;
      } catch (const InputError&) {
        ++refused;
      } catch (const std::exception& e) {
        const std::string keep = (fs::temp_directory_path() / "millsim_fuzz_checkpoint_failure.msc").string();
        fs::copy_file(path, keep, fs::copy_options::overwrite_existing);
        FAIL("iteration " << iterations << " (mode " << mode << ", MILLSIM_FUZZ_SEED=" << seed << ") threw a non-input error: " << e.what()
                          << "; input kept in " << keep);
      }
      ++iterations;
    }
    MESSAGE("checkpoints: " << iterations << " inputs, " << accepted << " taken up, " << refused << " refused; MILLSIM_FUZZ_SEED=" << seed);
    CHECK(iterations > 50);
    CHECK(refused > 0);
    fs::remove_all(D);
  }
}
