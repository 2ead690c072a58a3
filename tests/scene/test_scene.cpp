// Scene files: defaults, includes, overrides, and one test per kind of bad input.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_helpers.h"
#include "scene/scene_loader.h"
#include "scene/scene_schema.h"
#include "util/error.h"

using namespace millsim;

namespace {

/// The error message load_scene_text gives for a scene, or "" when it loads.
std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    load_scene_text(text, "bad.toml", sets, MILLSIM_SCENES_DIR "/paper");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& msg, const std::string& part) { return msg.find(part) != std::string::npos; }

}  // namespace

TEST_SUITE("scene") {
  TEST_CASE("an empty scene takes the documented defaults and has no coal, no renderer, no tracker") {
    const Scene s = load_scene_text("", "empty.toml");
    CHECK(s.mill.radius_m == 1.75);
    CHECK(s.run.slice_length_m == 0.25);
    CHECK_FALSE(s.coal.present);
    CHECK_FALSE(s.outputs.snapshots.enabled);
    CHECK_FALSE(s.outputs.tracker);
    CHECK(s.engine.kind == EngineKind::Bullet);
  }

  TEST_CASE("the paper mill: 3.5 m x 6 m, 17.57 r/min = 77 % of critical") {
    const Scene s = load_scene(MILLSIM_SCENES_DIR "/paper/mill.toml");
    CHECK(s.mill.radius_m == 1.75);
    CHECK(s.mill.length_m == 6.0);
    CHECK(s.mill.speed_rad_s == doctest::Approx(17.57 * 2 * M_PI / 60));
    CHECK(s.speed_fraction_critical() == doctest::Approx(0.777).epsilon(0.002));
    CHECK(s.balls.load_kg == 38000);
    CHECK(s.balls.bulk_volume_m3() == doctest::Approx(8.12).epsilon(0.001));
  }

  TEST_CASE("a fill file includes the base mill and adds coal") {
    const Scene s = load_scene(MILLSIM_SCENES_DIR "/paper/fill15.toml");
    CHECK(s.coal.present);
    CHECK(s.coal.fill_fraction == doctest::Approx(0.15));
    CHECK(s.coal.radius_m == 0.01);
    CHECK(s.mill.liner.lifters > 0);
    CHECK(s.name == "fill15");
  }

  TEST_CASE("an include is overridden by the including file, --set overrides both") {
    const Scene s = load_scene_text("include = \"mill.toml\"\n[mill]\nspeed_frac_critical = 0.5\n", "over.toml",
                                    {"run.slice_length_m=0.3", "engine.kind=dem", "outputs.tracker=false"}, MILLSIM_SCENES_DIR "/paper");
    CHECK(s.mill.speed_rad_s == doctest::Approx(0.5 * std::sqrt(9.81 / 1.75)));
    CHECK(s.mill.length_m == 6.0);
    CHECK(s.run.slice_length_m == 0.3);
    CHECK(s.engine.kind == EngineKind::Dem);
    CHECK_FALSE(s.outputs.tracker);
  }

  TEST_CASE("speed given both ways is refused") {
    const std::string m = error_of("include = \"mill.toml\"\n[mill]\nspeed_frac_critical = 0.5\nspeed_rpm = 3.0\n");
    CHECK(has(m, "mill.speed"));
    CHECK(has(m, "one of them"));
  }

  TEST_CASE("bad input: unknown key names the file, line, key and the allowed keys") {
    const std::string m = error_of("[mill]\ndiameter_m = 3.5\nlenght_m = 6.0\n");
    CHECK(has(m, "bad.toml:3: mill.lenght_m: unknown key"));
    CHECK(has(m, "length_m"));
  }

  TEST_CASE("bad input: unknown section") {
    const std::string m = error_of("[mil]\ndiameter_m = 3.5\n");
    CHECK(has(m, "bad.toml:1: mil: unknown key"));
    CHECK(has(m, "mill"));
  }

  TEST_CASE("bad input: wrong type") {
    const std::string m = error_of("[mill]\ndiameter_m = \"big\"\n");
    CHECK(has(m, "bad.toml:2: mill.diameter_m: wrong type"));
    CHECK(has(m, "a number (m)"));
    const std::string m2 = error_of("[mill]\nshell_staves = 72.5\n");
    CHECK(has(m2, "mill.shell_staves: wrong type"));
  }

  TEST_CASE("bad input: negative or zero sizes") {
    CHECK(has(error_of("[mill]\ndiameter_m = -3.5\n"), "bad.toml:2: mill.radius_m: -1.75 m is out of range"));
    CHECK(has(error_of("[mill]\nlength_m = 0\n"), "bad.toml:2: mill.length_m"));
    CHECK(has(error_of("[charge]\nball_diameter_min_m = 0.0\n"), "charge.ball_diameter_min_m"));
    CHECK(has(error_of("[charge]\nball_load_kg = -1\n"), "charge.ball_load_kg"));
    CHECK(has(error_of("[charge.coal]\nfill_pct = 5\nradius_m = 0\n"), "charge.coal.radius_m"));
  }

  TEST_CASE("bad input: a fill level that puts the bed above the mill axis") {
    const std::string m = error_of("include = \"mill.toml\"\n[charge.coal]\nfill_pct = 60\n");
    CHECK(has(m, "bad.toml:3: charge.coal.fill_pct: 60 % puts the static bed surface"));
    CHECK(has(m, "above the mill axis"));
    CHECK(has(m, "41.8"));  // the largest allowed fill for this mill and load
    CHECK(error_of("include = \"mill.toml\"\n[charge.coal]\nfill_pct = 41\n").empty());
  }

  TEST_CASE("bad input: speed <= 0") {
    CHECK(has(error_of("[mill]\nspeed_rpm = 0\n"), "bad.toml:2: mill.speed_rpm: 0 r/min is not allowed"));
    CHECK(has(error_of("[mill]\nspeed_frac_critical = -0.5\n"), "bad.toml:2: mill.speed_rpm"));
  }

  TEST_CASE("bad input: a slice too thin for the largest ball") {
    const std::string m = error_of("[run]\nslice_length_m = 0.05\n");
    CHECK(has(m, "bad.toml:2: run.slice_length_m: 0.05 m is too thin"));
    CHECK(has(m, ">= 1.5 x its diameter = 0.09 m"));
  }

  TEST_CASE("bad input: a missing file, a missing include, an include cycle") {
    std::string m;
    try {
      load_scene("/nonexistent/scene.toml");
    } catch (const InputError& e) {
      m = e.what();
    }
    CHECK(has(m, "/nonexistent/scene.toml"));
    CHECK(has(m, "cannot open"));
    const std::string m2 = error_of("include = \"nope.toml\"\n");
    CHECK(has(m2, "bad.toml:1: include: cannot open"));
    CHECK(has(m2, "nope.toml"));
  }

  TEST_CASE("bad input: --set with an unknown key or a bad value names --set") {
    CHECK(has(error_of("", {"mill.colour=red"}), "--set: mill.colour: unknown key"));
    CHECK(has(error_of("", {"mill.diameter_m=-1"}), "--set: mill.radius_m"));
    CHECK(has(error_of("", {"engine.kind=ode"}), "--set: engine.kind: 'ode' is not allowed; allowed: \"bullet\", \"dem\""));
    CHECK(has(error_of("", {"nokey"}), "--set"));
  }

  TEST_CASE("bad input: TOML syntax errors give the line") { CHECK(has(error_of("[mill]\ndiameter_m = = 3\n"), "bad.toml:2: TOML syntax error")); }

  TEST_CASE("bad input: out-of-range coefficients and enumerations") {
    CHECK(has(error_of("[contact.ball_ball]\nrestitution = 1.5\n"), "bad.toml:2: contact.ball_ball.restitution"));
    CHECK(has(error_of("[contact.ball_wall]\nfriction = -0.1\n"), "contact.ball_wall.friction"));
    CHECK(has(error_of("[outputs.snapshots]\ncolor = \"plaid\"\n"), "outputs.snapshots.color"));
    CHECK(has(error_of("[run]\nstartup_s = 9\nduration_s = 2\n"), "run.startup_s"));
  }

  TEST_CASE("the schema: the Scene struct's defaults are the table's, and default_scene() is Scene{}") {
    const Scene plain{};
    const Scene def = default_scene();
    int checked = 0;
    for (const SceneKey& k : scene_keys()) {
      if (!k.get || k.required || k.presence) continue;
      CAPTURE(k.dotted());
      CHECK(k.get(plain) == k.def);
      CHECK(k.get(def) == k.def);
      ++checked;
    }
    CHECK(checked > 70);
    CHECK(plain.contact[PairType::BallBall].restitution == 0.3);  // was 0.5 in the struct, 0.3 everywhere else
    CHECK_FALSE(plain.outputs.snapshots.enabled);                 // presence: no section, no renderer
  }

  TEST_CASE("the schema: every key is read by the loader, into the field its getter reads") {
    for (const SceneKey& k : scene_keys()) {
      if (!k.set || k.presence) continue;
      CAPTURE(k.dotted());
      // A value next to the default, inside the key's range.
      KeyValue v = k.def;
      if (auto* d = std::get_if<double>(&v)) {
        if (*d != 0)
          *d = *d * 1.01 <= k.range.hi ? *d * 1.01 : *d * 0.99;
        else
          *d = k.range.lo > 0 ? k.range.lo : std::min(k.range.hi, 1e-3);
      } else if (auto* i = std::get_if<std::int64_t>(&v)) {
        *i = *i + 1 <= k.range.hi ? *i + 1 : *i - 1;
      } else if (auto* b = std::get_if<bool>(&v)) {
        *b = !*b;
      } else if (auto* str = std::get_if<std::string>(&v); str && !k.choices.empty()) {
        *str = k.choices.back();
      }
      // Keys whose neighbour values must keep a rule of their own: a bin that divides 360, a power of two.
      if (k.dotted() == "outputs.vibration.bin_deg") v = 2.0;
      if (k.dotted() == "outputs.vibration.psd_segment") v = std::int64_t(8192);
      // A mesh liner needs its own keys: the wave liner (the STL liner needs a file: tests/engine/test_mesh_liner.cpp).
      if (k.dotted() == "mill.liner.kind") v = std::string("wave");
      std::vector<std::string> sets;
      if (k.section == "charge.coal") sets.push_back("charge.coal.fill_pct=5");
      if (k.section == "mill.liner")
        sets.insert(sets.end(), {"mill.liner.lifters=12", "mill.liner.lifter_height_m=0.1", "mill.liner.lifter_width_m=0.1", "mill.liner.wave_count=8",
                                 "mill.liner.wave_amplitude_m=0.05"});
      // The DEM's stiffness keys are read by one stiffness rule each (the rule's own values: "constant" needs a stiffness).
      if (k.dotted() == "engine.dem.contact_time_s") sets.push_back("engine.dem.stiffness=contact_time");
      if (k.dotted() == "engine.dem.stiffness_N_m") sets.push_back("engine.dem.stiffness=constant");
      if (k.dotted() == "engine.dem.stiffness") sets.push_back("engine.dem.stiffness_N_m=1e6");
      // The particle fields are written into the frames.
      if (k.dotted() == "outputs.particle_forces") sets.push_back("outputs.frames_every_s=0.1");
      sets.push_back(k.dotted() + "=" + format_value(v));
      Scene s;
      try {
        s = load_scene_text("", "all.toml", sets);
      } catch (const InputError& e) {
        FAIL_CHECK(e.what());
        continue;
      }
      CHECK(s.where(k.dotted()).rfind("--set", 0) == 0);
      if (const auto* d = std::get_if<double>(&v))
        CHECK(std::get<double>(k.get(s)) == doctest::Approx(*d));
      else
        CHECK(k.get(s) == v);
    }
  }

  TEST_CASE("the schema: millsim check's resolved keys load back as the same scene") {
    const Scene a = load_scene(MILLSIM_SCENES_DIR "/paper/fill15.toml");
    const std::string text = resolved_scene_keys(a);
    CHECK(has(text, "radius_m = 1.75  # m; "));
    CHECK(has(text, "[charge.coal]\nfill_pct = 15.0  # %; "));
    const Scene b = load_scene_text(text, "resolved.toml");
    for (const SceneKey& k : scene_keys()) {
      if (!k.get || !k.used_by(a)) continue;
      CAPTURE(k.dotted());
      const KeyValue va = k.get(a), vb = k.get(b);
      if (const auto* d = std::get_if<double>(&va))
        CHECK(std::get<double>(vb) == doctest::Approx(*d).epsilon(1e-15));
      else
        CHECK(va == vb);
    }
  }

  TEST_CASE("the schema: docs/scenes.md's key table is the one millsim keys --markdown prints") {
    const std::string readme = millsim::test::slurp(MILLSIM_SCENES_DIR "/../docs/scenes.md");
    REQUIRE(!readme.empty());
    bool found = false;
    const std::string block = millsim::test::marked_block(readme, "keys", &found);
    REQUIRE(found);
    INFO("regenerate with: millsim keys --markdown, pasted between the keys:begin and keys:end lines of docs/scenes.md");
    CHECK(block == scene_keys_markdown());
  }
}
