// The bounds on scene text before the TOML parser sees it (scene/toml_guard.h): the size of a file, and the
// parts of a dotted key in a section header, before an '=' and in an inline table; the refusal names the file,
// the line and the key, and what is allowed.
#include <doctest/doctest.h>

#include <string>

#include "scene/toml_guard.h"
#include "util/error.h"

using namespace millsim;

namespace {
/// A dotted key of n parts: a.a.a...
std::string dotted(int n) {
  std::string k = "a";
  for (int i = 1; i < n; ++i) k += ".a";
  return k;
}
}  // namespace

TEST_CASE("toml guard: scene text within the bounds passes" * doctest::test_suite("scene")) {
  CHECK_NOTHROW(check_scene_text("[mill]\ndiameter_m = 3.5\n[charge.coal]\nfill_pct = 15\n", "ok.toml"));
  CHECK_NOTHROW(check_scene_text("[" + dotted(kMaxKeyParts) + "]\n" + dotted(kMaxKeyParts) + " = 1\nx = { " + dotted(kMaxKeyParts - 1) + " = 2 }\n", "deep.toml"));
  // Dots inside strings and comments are no key parts.
  CHECK_NOTHROW(check_scene_text("title = '" + dotted(200) + "'\n# " + dotted(200) + "\n", "strings.toml"));
}

TEST_CASE("toml guard: too many parts of a dotted key are refused with the file, line and bound" * doctest::test_suite("scene")) {
  const std::string deep = dotted(kMaxKeyParts + 1);
  for (const std::string& text : {"x = 1\n[" + deep + "]\n", "x = 1\n" + deep + " = 1\n", "x = 1\ny = { " + deep + " = 1 }\n"}) {
    INFO(text);
    CHECK_THROWS_WITH_AS(check_scene_text(text, "hostile.toml"),
                         doctest::Contains(("hostile.toml:2: a dotted key of more than " + std::to_string(kMaxKeyParts) + " parts").c_str()), InputError);
  }
}

TEST_CASE("toml guard: a file above the size bound is refused before it is read as TOML" * doctest::test_suite("scene")) {
  const std::string big(kMaxSceneBytes + 1, ' ');
  CHECK_THROWS_WITH_AS(check_scene_text(big, "big.toml"), doctest::Contains("big.toml"), InputError);
  CHECK_NOTHROW(check_scene_text(std::string(kMaxSceneBytes, ' '), "edge.toml"));
}
