// A seeded mutation fuzz loop over the scene reader (TOML, includes, validation and the work bound) and the
// frame reader (.msf header and data, and the scene a frame stores, as millsim render reads it). Every
// mutated input must be read or refused with an InputError; any other exception fails the test with the
// seed and iteration that reproduce it (a crash or a hang shows as the test binary dying or timing out).
//
// Environment (docs/hostile_input.md):
//   MILLSIM_FUZZ_SEED        seed of the mutations (default 1)
//   MILLSIM_FUZZ_SECONDS     time per target (default 8 s; the suite's two targets then take ~16 s)
//   MILLSIM_FUZZ_ITERATIONS  iterations per target instead of a time budget (exact reproduction)
#include <doctest/doctest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_helpers.h"
#include "io/frame_file.h"
#include "scene/scene_loader.h"
#include "util/error.h"
#include "util/random.h"

using namespace millsim;
namespace fs = std::filesystem;

namespace {

const std::string kCorpus = std::string(MILLSIM_SCENES_DIR) + "/../tests/fuzz_corpus";

double env_number(const char* name, double def) {
  const char* v = std::getenv(name);
  return v && *v ? std::atof(v) : def;
}

const std::vector<std::string> kTokens = {"1e308",
                                          "-1",
                                          "0",
                                          "nan",
                                          "inf",
                                          "-inf",
                                          "4294967332",
                                          "9223372036854775807",
                                          "-9223372036854775808",
                                          "18446744073709551615",
                                          "1e-300",
                                          "\"",
                                          "'",
                                          "[",
                                          "]",
                                          "{",
                                          "}",
                                          "=",
                                          ".",
                                          "\n",
                                          ",",
                                          "#",
                                          "true",
                                          "null",
                                          "\"\"\"",
                                          "[]",
                                          "{}",
                                          "\\u0000",
                                          "\xff",
                                          "include = \"small_mill.toml\"\n",
                                          "include = \"classes_dem.toml\"\n",
                                          "[[a]]\n",
                                          "a.b.c.d.e.f.g.h = 1\n",
                                          "[charge.coal]\n",
                                          "ball_classes = [{diameter_m = 0.02, mass_fraction = 1}]\n",
                                          "frames_every_s = 1e-300\n",
                                          "shell_staves = 4294967332\n"};

/// One to four random edits of `in`: bit flips, random bytes, tokens, deletions, duplications, splices.
std::string mutate(const std::string& in, const std::vector<std::string>& corpus, Rng& rng) {
  std::string s = in;
  const int edits = 1 + int(rng.below(4));
  for (int e = 0; e < edits; ++e) {
    const size_t pos = s.empty() ? 0 : size_t(rng.below(s.size()));
    switch (rng.below(7)) {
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
      case 4: {
        const size_t len = size_t(1 + rng.below(64));
        if (pos < s.size()) s.insert(pos, s.substr(pos, len));
        break;
      }
      case 5: {
        // Replace a run of digits with another number.
        size_t b = pos;
        while (b < s.size() && !std::isdigit(static_cast<unsigned char>(s[b]))) ++b;
        size_t end = b;
        while (end < s.size() && (std::isdigit(static_cast<unsigned char>(s[end])) || s[end] == '.')) ++end;
        if (b < s.size()) s.replace(b, end - b, kTokens[size_t(rng.below(10))]);
        break;
      }
      default: {
        const std::string& other = corpus[size_t(rng.below(corpus.size()))];
        if (!other.empty()) {
          const size_t from = size_t(rng.below(other.size()));
          s.insert(pos, other.substr(from, size_t(1 + rng.below(128))));
        }
      }
    }
  }
  return s;
}

struct FuzzStats {
  long iterations = 0, accepted = 0, refused = 0;
  double seconds = 0;
};

/// Runs `target` on mutations of the seeds until the budget is spent; fails on anything but InputError.
FuzzStats fuzz(const char* name, const std::vector<std::string>& seeds, const std::function<void(const std::string&)>& target) {
  const auto seed = static_cast<std::uint64_t>(env_number("MILLSIM_FUZZ_SEED", 1));
  const long max_iterations = long(env_number("MILLSIM_FUZZ_ITERATIONS", 0));
  const double budget_s = env_number("MILLSIM_FUZZ_SECONDS", 8);
  Rng rng(seed * 1000003u + std::hash<std::string>{}(name));
  FuzzStats st;
  const auto t0 = std::chrono::steady_clock::now();
  std::string previous = seeds.front();
  for (;;) {
    if (max_iterations > 0 ? st.iterations >= max_iterations
                           : std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= budget_s)
      break;
    // Mostly fresh mutations of a seed; sometimes a mutation of the last input, to go deeper.
    const std::string& base = rng.below(4) == 0 ? previous : seeds[size_t(rng.below(seeds.size()))];
    const std::string input = mutate(base, seeds, rng);
    try {
      target(input);
      ++st.accepted;
    } catch (const InputError&) {
      ++st.refused;
    } catch (const std::exception& e) {
      const std::string keep = (fs::temp_directory_path() / (std::string("millsim_fuzz_") + name + "_failure")).string();
      std::ofstream(keep, std::ios::binary) << input;
      FAIL(std::string(name) << ": iteration " << st.iterations << " (MILLSIM_FUZZ_SEED=" << seed << ") threw a non-input error: " << e.what()
                             << "; input kept in " << keep);
    }
    previous = input;
    ++st.iterations;
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  MESSAGE(std::string(name) << ": " << st.iterations << " inputs in " << st.seconds << " s (" << long(st.iterations / std::max(st.seconds, 1e-9))
                            << " per s), " << st.accepted << " read, " << st.refused << " refused; MILLSIM_FUZZ_SEED=" << seed);
  return st;
}

}  // namespace

TEST_SUITE("hostile") {
  TEST_CASE("fuzz: the scene reader reads or refuses every mutated scene") {
    std::vector<std::string> seeds;
    for (const char* f : {"small_mill.toml", "classes_dem.toml"}) seeds.push_back(millsim::test::slurp(kCorpus + "/" + f));
    REQUIRE(!seeds.front().empty());
    const FuzzStats st = fuzz("scene", seeds, [](const std::string& text) { load_scene_text(text, "fuzz.toml", {}, kCorpus); });
    CHECK(st.iterations > 100);
    CHECK(st.refused > 0);
    CHECK(st.accepted > 0);  // the mutations are not all so broken that only the TOML parser is exercised
  }

  TEST_CASE("fuzz: the frame reader reads or refuses every mutated frame, and the scene it stores") {
    const std::vector<std::string> seeds = {millsim::test::slurp(kCorpus + "/three_particles.msf")};
    REQUIRE(seeds.front().size() > 16);
    const std::string path = millsim::test::temp_dir("fuzz_frame") + ".msf";
    const FuzzStats st = fuzz("frame", seeds, [&](const std::string& bytes) {
      std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
      const StoredFrame f = read_frame_binary(path);
      if (!f.scene_toml.empty()) load_scene_text(f.scene_toml, path + " (scene)");
    });
    fs::remove(path);
    CHECK(st.iterations > 100);
    CHECK(st.refused > 0);
    CHECK(st.accepted > 0);
  }
}
