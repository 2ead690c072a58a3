// The scene schema: the one table of every scene key (section, key, type, default, unit, allowed range,
// meaning), each bound to its Scene field by a getter and a setter. The loader reads keys by it (type,
// unknown keys), validate_scene() checks its ranges, `millsim check` prints a scene's resolved values by
// it, `millsim keys` prints it as the key table of docs/scenes.md, and a test checks that the Scene struct's
// initialisers and docs/scenes.md agree with it. Checks that relate two keys (spinup_s <= startup_s, ball
// diameters against the mill radius, ...) stay code in validate_scene(), named by this table's keys.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "scene/scene.h"

namespace millsim {

enum class KeyType : std::uint8_t {
  Number,       ///< a float or integer TOML value, stored as double
  Integer,      ///< an integer that fits an int
  Seed,         ///< an integer >= 0 of 64 bits (run.seed)
  Boolean,      ///< true or false
  Choice,       ///< one of a list of strings
  Text,         ///< any string
  BallClasses,  ///< the list of {diameter_m, mass_fraction} tables (read and checked by their own code)
  SizeTable,    ///< a list of [diameter_m, cumulative mass fraction] pairs (read and checked by their own code)
  RosinRammler, ///< the table {d63_m, n, diameter_min_m, diameter_max_m, classes} (read and checked by its own code)
  Include,      ///< include = "file" or a list of files (resolved before the keys are read)
};
const char* key_type_name(KeyType t);

/// A key's value: double (Number), int64 (Integer, Seed), bool (Boolean), string (Choice, Text).
using KeyValue = std::variant<double, std::int64_t, bool, std::string>;

/// Allowed values of a numeric key: lo <= v <= hi (lo < v when lo_open), always finite.
struct KeyRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  /// Said instead of "is out of range" when the value is above hi (engine.dt_s: "is far too large").
  const char* above_hi = nullptr;
  bool bounded() const;
  bool contains(double v) const;
};
KeyRange positive();                     ///< > 0
KeyRange at_least(double lo);            ///< >= lo
KeyRange between(double lo, double hi);  ///< lo <= v <= hi

struct SceneKey {
  std::string section;  ///< dotted section ("mill.liner"); "" for the top level
  std::string key;      ///< key within the section ("lifters")
  KeyType type = KeyType::Number;
  std::string unit;                                  ///< SI unit ("m", "kg/m^3", "1" for a ratio, a count's noun: "staves"); "" if not numeric
  KeyValue def;                                      ///< default: the value the Scene struct's initialiser gives
  std::string def_note;                              ///< what the default means ("all cores: dem_threads, src/scene/automatic_values.h"), or ""
  KeyRange range;                                    ///< Number, Integer and Seed keys
  std::vector<std::string> choices;                  ///< Choice keys
  std::string meaning;                               ///< one line
  std::string limits;                                ///< limits set by other keys, checked by validate_scene()'s code ("<= mill.radius_m / 4")
  std::string alternative_to;                        ///< dotted key this one replaces (diameter_m for radius_m); its checks are that key's
  bool required = false;                             ///< must be given when its section is (charge.coal.fill_pct)
  bool presence = false;                             ///< its default applies only when the section is given (outputs.snapshots.enabled)
  std::function<KeyValue(const Scene&)> get;         ///< empty for BallClasses and Include
  std::function<void(Scene&, const KeyValue&)> set;  ///< empty for BallClasses and Include
  std::function<bool(const Scene&)> active;          ///< empty: always; else whether the scene uses the key

  std::string dotted() const { return section.empty() ? key : section + "." + key; }
  bool used_by(const Scene& s) const { return !active || active(s); }
  /// The unit as messages write it after a number: "" for ratios, else " m".
  std::string unit_suffix() const;
  /// Allowed values as one phrase: "0.001 <= value <= 100 m", "> 0 s", "\"sap\", \"dbvt\"", "true or false".
  std::string allowed() const;
  /// What the loader's type error asks for: "a number (m)", "an integer", "true or false", ...
  std::string expected() const;
};

/// One [section] of a scene file.
struct SceneSection {
  std::string path;     ///< dotted ("engine.bullet"); "" for the top level
  std::string meaning;  ///< one line
  /// Non-empty for a section that is optional: called when the file gives it, before its keys are read
  /// (no [charge.coal], no coal); its keys are then read and checked only when it is given.
  std::function<void(Scene&)> on_present;
};

/// Every key, in the order the loader reads them ([run] first: a fraction of critical speed needs g).
const std::vector<SceneKey>& scene_keys();
/// Every section, parents before children, in the same order.
const std::vector<SceneSection>& scene_sections();
/// The key of a dotted name; nullptr if there is none.
const SceneKey* find_scene_key(const std::string& dotted);
/// As find_scene_key, for names in code: a name not in the table is a bug (std::logic_error).
const SceneKey& scene_key(const std::string& dotted);

/// A number as messages write it (6 significant digits: 1e+06, 0.4375).
std::string format_key_number(double v);
/// A value as the key table writes it: 1.75, 72, true, "sap".
std::string format_value(const KeyValue& v);

/// The reference table of all keys as markdown (what `millsim keys` prints and docs/scenes.md holds).
std::string scene_keys_markdown();
/// Every key the scene uses with its resolved value, as TOML with the unit and where it was set in comments.
std::string resolved_scene_keys(const Scene& s);

}  // namespace millsim
