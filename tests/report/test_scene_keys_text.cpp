// scene_keys_text (report/scene_keys_text.h): three lines a key (default and unit, type and allowed values,
// meaning), for a key with a default, one without a value (a note instead) and a required one; every key of
// the schema in it, in the schema's order.
#include <doctest/doctest.h>

#include <sstream>
#include <string>

#include "report/scene_keys_text.h"
#include "scene/scene_schema.h"

using namespace millsim;

TEST_CASE("scene keys text: known keys' three lines" * doctest::test_suite("report")) {
  const std::string t = scene_keys_text();
  CHECK(t.find("\nrun.gravity_m_s2 = 9.81 m/s^2\n    number; allowed: 0 <= value <= 1000 m/s^2\n    gravitational acceleration\n") !=
        std::string::npos);
  CHECK(t.find("\nmill.diameter_m = 3.5 m\n    number; allowed: 0.002 <= value <= 200 m\n    alternative to radius_m: the inner shell diameter 2R\n") !=
        std::string::npos);
  // No default value: the note stands in ("none"); a required key says so.
  CHECK(t.find("\ninclude = none\n    string or list; allowed: ") != std::string::npos);
  CHECK(t.find("\ncharge.coal.fill_pct = required\n    number; allowed: >= 0 %; a static bed below the mill axis\n") != std::string::npos);
  CHECK(t.rfind("title = \"\"\n    string; allowed: a string\n", 0) == 0);
}

TEST_CASE("scene keys text: every schema key once, in order, three lines each" * doctest::test_suite("report")) {
  const std::string t = scene_keys_text();
  std::istringstream in(t);
  std::string a, b, c;
  size_t keys = 0;
  bool layout = true;
  const auto& all = scene_keys();
  while (std::getline(in, a)) {
    layout = layout && std::getline(in, b) && std::getline(in, c);
    layout = layout && keys < all.size() && a.rfind(all[keys].dotted() + " = ", 0) == 0;
    layout = layout && b.rfind("    ", 0) == 0 && b.find("; allowed: ") != std::string::npos && c.rfind("    ", 0) == 0;
    ++keys;
  }
  CHECK(layout);
  CHECK(keys == all.size());
  CHECK(keys > 100);  // the schema has well over a hundred keys
}
