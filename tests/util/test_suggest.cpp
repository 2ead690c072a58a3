// The nearest-name suggestion behind "did you mean ...?" (util/suggest.h): its distance and when it stays quiet.
#include <doctest/doctest.h>

#include "util/suggest.h"

using namespace millsim;

TEST_CASE("suggest: the optimal-string-alignment distance" * doctest::test_suite("cli")) {
  CHECK(edit_distance("", "") == 0);
  CHECK(edit_distance("abc", "") == 3);
  CHECK(edit_distance("engin", "engine") == 1);               // a letter left out
  CHECK(edit_distance("stduy", "study") == 1);                // two neighbours swapped
  CHECK(edit_distance("critcal", "critical") == 1);
  CHECK(edit_distance("kitten", "sitting") == 3);
  CHECK(edit_distance("ENGINE", "engine") == 0);              // case-insensitive
  CHECK(edit_distance("ca", "abc") == 3);                     // OSA, not full Damerau (that gives 2)
  CHECK(edit_distance("speed_frac_critcal", "speed_frac_critical") == 1);
}

TEST_CASE("suggest: the nearest name when it is a slip, nothing when it is far or tied" * doctest::test_suite("cli")) {
  const std::vector<std::string> options = {"engine", "set", "out", "quiet", "resume", "stop-at"};
  CHECK(nearest_name("engin", options) == "engine");
  CHECK(nearest_name("qiuet", options) == "quiet");
  CHECK(nearest_name("frobnicate", options).empty());
  CHECK(nearest_name("xyz", options).empty());                 // 3 letters: at most 1 edit
  CHECK(nearest_name("sat", {"set", "sit"}).empty());          // two at distance 1: no guess
  CHECK(nearest_name("engine", options).empty());              // the name itself is no suggestion
  CHECK(did_you_mean("engin", options, "--") == " (did you mean '--engine'?)");
  CHECK(did_you_mean("xyz", options).empty());
}
