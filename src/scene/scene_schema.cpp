#include "scene/scene_schema.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace millsim {

// ---- Ranges and formatting -------------------------------------------------

bool KeyRange::bounded() const { return std::isfinite(lo) && std::isfinite(hi); }

bool KeyRange::contains(double v) const { return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi; }

KeyRange positive() { return KeyRange{0.0, std::numeric_limits<double>::infinity(), true}; }
KeyRange at_least(double lo) { return KeyRange{lo, std::numeric_limits<double>::infinity(), false}; }
KeyRange between(double lo, double hi) { return KeyRange{lo, hi, false}; }

const char* key_type_name(KeyType t) {
  switch (t) {
    case KeyType::Number:
      return "number";
    case KeyType::Integer:
      return "integer";
    case KeyType::Seed:
      return "integer";
    case KeyType::Boolean:
      return "boolean";
    case KeyType::Choice:
      return "string";
    case KeyType::Text:
      return "string";
    case KeyType::BallClasses:
    case KeyType::SizeTable:
      return "list";
    case KeyType::RosinRammler:
      return "table";
    case KeyType::Include:
      return "string or list";
  }
  return "?";
}

std::string format_key_number(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

namespace {

std::string quoted_list(const std::vector<std::string>& items) {
  std::string list;
  for (const auto& a : items) list += (list.empty() ? "\"" : ", \"") + a + "\"";
  return list;
}

/// A TOML basic string: quotes, backslashes and control characters escaped.
std::string toml_string(const std::string& s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += char(c);
    } else if (c < 0x20 || c == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o += char(c);
    }
  }
  return o + "\"";
}

/// The shortest text that reads back as the same double, marked as a float for TOML (6.0, not 6).
std::string exact_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[64];
  auto r = std::to_chars(b, b + sizeof b, v);
  std::string s(b, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

std::string format_value(const KeyValue& v) {
  if (const auto* d = std::get_if<double>(&v)) return format_key_number(*d);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  return "\"" + std::get<std::string>(v) + "\"";
}

std::string SceneKey::unit_suffix() const { return unit.empty() || unit == "1" ? std::string() : " " + unit; }

std::string SceneKey::allowed() const {
  switch (type) {
    case KeyType::Number:
    case KeyType::Integer:
    case KeyType::Seed:
      if (range.bounded()) return format_key_number(range.lo) + " <= value <= " + format_key_number(range.hi) + unit_suffix();
      if (range.lo_open && range.lo == 0) return "a finite value > 0" + unit_suffix();
      if (std::isfinite(range.lo)) return ">= " + format_key_number(range.lo) + unit_suffix();
      return "any finite number" + unit_suffix();
    case KeyType::Boolean:
      return "true or false";
    case KeyType::Choice:
      return quoted_list(choices);
    case KeyType::Text:
      return "a string";
    case KeyType::BallClasses:
      return "one or more {diameter_m, mass_fraction}, fractions summing to 1";
    case KeyType::SizeTable:
      return "[[diameter_m, cumulative mass fraction], ...]: two points or more, diameters ascending, fractions from 0 to 1";
    case KeyType::RosinRammler:
      return "{d63_m, n, diameter_min_m, diameter_max_m, classes = 8}: d63_m > 0, 0.3 <= n <= 10, 0 < diameter_min_m < diameter_max_m, 1 to 64 classes";
    case KeyType::Include:
      return "a file name or a list of them, relative to the including file";
  }
  return "";
}

std::string SceneKey::expected() const {
  switch (type) {
    case KeyType::Number:
      return "a number (" + unit + ")";
    case KeyType::Integer:
    case KeyType::Seed:
      return "an integer";
    case KeyType::Boolean:
      return "true or false";
    case KeyType::Choice:
      return "a string, one of " + quoted_list(choices);
    case KeyType::Text:
      return "a string";
    case KeyType::BallClasses:
    case KeyType::SizeTable:
      return "a list";
    case KeyType::RosinRammler:
      return "a table";
    case KeyType::Include:
      return "a file name string or a list of them";
  }
  return "";
}

// ---- The table --------------------------------------------------------------

namespace {

KeyValue value_of(double v) { return v; }
KeyValue value_of(int v) { return std::int64_t(v); }
KeyValue value_of(std::uint64_t v) { return std::int64_t(v); }
KeyValue value_of(bool v) { return v; }
KeyValue value_of(const std::string& v) { return v; }
template <NamedEnum E>
KeyValue value_of(E e) {
  return std::string(enum_name(e));
}

void assign(const KeyValue& v, double& f) { f = std::get<double>(v); }
void assign(const KeyValue& v, int& f) { f = static_cast<int>(std::get<std::int64_t>(v)); }
void assign(const KeyValue& v, std::uint64_t& f) { f = static_cast<std::uint64_t>(std::get<std::int64_t>(v)); }
void assign(const KeyValue& v, bool& f) { f = std::get<bool>(v); }
void assign(const KeyValue& v, std::string& f) { f = std::get<std::string>(v); }
template <NamedEnum E>
void assign(const KeyValue& v, E& f) {
  const std::string& name = std::get<std::string>(v);
  const std::optional<E> e = enum_from_name<E>(name);
  if (!e) throw std::logic_error("scene schema: '" + name + "' is not a name of the key's enum");  // the loader checks the choices first
  f = *e;
}

// The getter and setter of a plain field of Scene.
#define MILLSIM_FIELD(expr) [](const Scene& s) -> KeyValue { return value_of(s.expr); }, [](Scene& s, const KeyValue& v) { assign(v, s.expr); }

using Get = std::function<KeyValue(const Scene&)>;
using Set = std::function<void(Scene&, const KeyValue&)>;

/// Builds one entry; the chained calls add what only some keys have.
struct Def {
  SceneKey k;
  Def& note(std::string n) {
    k.def_note = std::move(n);
    return *this;
  }
  Def& limits(std::string l) {
    k.limits = std::move(l);
    return *this;
  }
  Def& alternative_to(std::string a) {
    k.alternative_to = std::move(a);
    return *this;
  }
  Def& required() {
    k.required = true;
    return *this;
  }
  Def& presence() {
    k.presence = true;
    return *this;
  }
  Def& when(std::function<bool(const Scene&)> a) {
    k.active = std::move(a);
    return *this;
  }
};

Def entry(std::string section, std::string key, KeyType type, std::string unit, KeyValue def, KeyRange range, std::string meaning, Get get, Set set) {
  Def d;
  d.k.section = std::move(section);
  d.k.key = std::move(key);
  d.k.type = type;
  d.k.unit = std::move(unit);
  d.k.def = std::move(def);
  d.k.range = range;
  d.k.meaning = std::move(meaning);
  d.k.get = std::move(get);
  d.k.set = std::move(set);
  return d;
}
Def number(std::string section, std::string key, double def, std::string unit, KeyRange range, std::string meaning, Get g, Set s) {
  return entry(std::move(section), std::move(key), KeyType::Number, std::move(unit), def, range, std::move(meaning), std::move(g), std::move(s));
}
Def integer(std::string section, std::string key, std::int64_t def, std::string unit, KeyRange range, std::string meaning, Get g, Set s) {
  return entry(std::move(section), std::move(key), KeyType::Integer, std::move(unit), def, range, std::move(meaning), std::move(g), std::move(s));
}
Def boolean(std::string section, std::string key, bool def, std::string meaning, Get g, Set s) {
  return entry(std::move(section), std::move(key), KeyType::Boolean, "", def, {}, std::move(meaning), std::move(g), std::move(s));
}
/// A key of an enum E: its allowed values are EnumNames<E>::names, in that order; its default is def's name.
template <NamedEnum E>
Def choice(std::string section, std::string key, E def, std::string meaning, Get g, Set s) {
  Def d = entry(std::move(section), std::move(key), KeyType::Choice, "", std::string(enum_name(def)), {}, std::move(meaning), std::move(g),
                std::move(s));
  d.k.choices.assign(EnumNames<E>::names.begin(), EnumNames<E>::names.end());
  return d;
}

bool bars_liner(const Scene& s) { return s.mill.liner.kind == LinerKind::Bars; }
bool has_lifters(const Scene& s) { return bars_liner(s) && s.mill.liner.lifters > 0; }
bool wave_liner(const Scene& s) { return s.mill.liner.kind == LinerKind::Wave; }
bool stl_liner(const Scene& s) { return s.mill.liner.kind == LinerKind::Stl; }
bool uniform_balls(const Scene& s) { return !s.balls.use_classes && s.balls.size_table.empty(); }
bool ball_classes(const Scene& s) { return s.balls.use_classes; }
bool ball_table(const Scene& s) { return !s.balls.size_table.empty(); }
bool coal_one_size(const Scene& s) { return s.coal.present && s.coal.size_table.empty() && !s.coal.rosin_rammler.given; }
bool coal_table(const Scene& s) { return s.coal.present && !s.coal.size_table.empty(); }
bool coal_rosin_rammler(const Scene& s) { return s.coal.present && s.coal.rosin_rammler.given; }
bool has_coal(const Scene& s) { return s.coal.present; }
bool has_snapshots(const Scene& s) { return s.outputs.snapshots.enabled; }
bool has_vibration(const Scene& s) { return s.outputs.vibration.enabled; }
bool dem(const Scene& s) { return s.engine.kind == EngineKind::Dem; }
bool dem_hertz(const Scene& s) { return dem(s) && s.engine.dem.contact_law == DemContactLaw::HertzMindlin; }
/// The DEM takes its stiffness from [materials]: stiffness = "modulus", or the Hertz-Mindlin law.
bool dem_modulus(const Scene& s) { return dem(s) && (dem_hertz(s) || s.engine.dem.stiffness == DemStiffness::Modulus); }
bool dem_linear(const Scene& s) { return dem(s) && !dem_hertz(s); }

/// What each pair type is, for the meaning column.
const char* pair_meaning(PairType t) {
  switch (t) {
    case PairType::BallBall:
      return "ball on ball";
    case PairType::BallCoal:
      return "ball on coal";
    case PairType::CoalCoal:
      return "coal on coal";
    case PairType::BallWall:
      return "ball on the shell and lifters";
    case PairType::CoalWall:
      return "coal on the shell and lifters";
    case PairType::BallEnd:
      return "ball on the end walls";
    case PairType::CoalEnd:
      return "coal on the end walls";
  }
  return "?";
}

std::vector<SceneKey> build_keys() {
  std::vector<SceneKey> keys;
  auto add = [&](const Def& d) { keys.push_back(d.k); };
  const double pi = std::numbers::pi;

  // Top level.
  add(entry("", "title", KeyType::Text, "", std::string(), {}, "free text for captions and reports", MILLSIM_FIELD(title)));
  add(entry("", "include", KeyType::Include, "", std::string(), {}, "base scene(s) loaded first; this file's keys override theirs", nullptr, nullptr)
          .note("none"));

  // [run] (read first: a fraction of critical speed needs g).
  const std::string R = "run";
  add(number(R, "slice_length_m", 0.25, "m", positive(), "axial length of the simulated slice", MILLSIM_FIELD(run.slice_length_m))
          .limits(">= 1.5 x the largest particle diameter; <= mill.length_m"));
  add(number(R, "settle_s", 1.0, "s", at_least(0), "settling time with the drum at rest (t < 0)", MILLSIM_FIELD(run.settle_s)));
  add(entry(R, "bed", KeyType::Text, "", std::string(), {},
            "bed to start from instead of settling: a settled_bed.msf of this mill, charge and seed (outputs.settled_bed; the run starts at t = 0), or a "
            "frame such a run wrote while the drum turned (frames/frame_N.msf; the run continues it from its time and drum angle); \"\" = settle",
            MILLSIM_FIELD(run.bed)));
  add(number(R, "spinup_s", 0.5, "s", at_least(0), "the drum speed ramps linearly from 0 to full over this time after t = 0",
             MILLSIM_FIELD(run.spinup_s))
          .limits("<= run.startup_s (--set run.startup_s=0 needs --set run.spinup_s=0 too)"));
  add(number(R, "startup_s", 1.0, "s", at_least(0), "rotation time before averages and statistics start", MILLSIM_FIELD(run.startup_s))
          .limits("<= run.duration_s"));
  add(number(R, "duration_s", 5.0, "s", at_least(0), "rotation time (t from 0 to duration_s)", MILLSIM_FIELD(run.duration_s)));
  add(entry(R, "seed", KeyType::Seed, "1", std::int64_t(1), at_least(0), "random seed of the charge builder", MILLSIM_FIELD(run.seed)));
  add(number(R, "gravity_m_s2", 9.81, "m/s^2", between(0, 1000), "gravitational acceleration", MILLSIM_FIELD(run.gravity_m_s2)));
  add(choice(R, "on_health", HealthAction::Stop, "what a failed health check does: end the run (exit 3) or count it and go on",
             MILLSIM_FIELD(run.on_health)));
  add(number(R, "max_overlap_rel", 0.75, "1", between(1e-3, 1.0), "health: largest allowed overlap / smaller radius",
             MILLSIM_FIELD(run.max_overlap_rel)));
  add(number(R, "warn_overlap_p99_rel", 0.10, "1", between(1e-4, 1.0),
             "warn (console and summary's overlap_warning) when a pair type's 99th-percentile overlap / smaller radius over the statistics window passes this",
             MILLSIM_FIELD(run.warn_overlap_p99_rel)));
  add(number(R, "max_particles", 2e6, "particles", between(1, 1e9), "refuse a scene whose charge would hold more particles",
             MILLSIM_FIELD(run.max_particles)));
  add(number(R, "max_steps", 1e8, "steps", between(1, 1e13), "refuse a run of more steps (settling and rotation)", MILLSIM_FIELD(run.max_steps)));

  // [mill]
  const std::string M = "mill";
  add(number(M, "radius_m", 1.75, "m", between(1e-3, kMaxMillRadius_m), "inner shell radius R", MILLSIM_FIELD(mill.radius_m))
          .limits("the charge builder's packing scan <= 25 x run.max_particles sites"));
  add(number(
          M, "diameter_m", 3.5, "m", between(2e-3, 2 * kMaxMillRadius_m), "alternative to radius_m: the inner shell diameter 2R",
          [](const Scene& s) -> KeyValue { return 2 * s.mill.radius_m; },
          [](Scene& s, const KeyValue& v) { s.mill.radius_m = 0.5 * std::get<double>(v); })
          .alternative_to("mill.radius_m"));
  add(number(M, "length_m", 6.0, "m", positive(), "full mill length L (the slice stands for part of it)", MILLSIM_FIELD(mill.length_m)));
  add(number(
          M, "speed_rpm", 1.8399 * 30 / pi, "r/min", positive(), "drum speed",
          [](const Scene& s) -> KeyValue { return s.mill.speed_rad_s * 30 / std::numbers::pi; },
          [](Scene& s, const KeyValue& v) { s.mill.speed_rad_s = std::get<double>(v) * 2 * std::numbers::pi / 60; })
          .note("omega = 1.8399 rad/s"));
  add(number(
          M, "speed_frac_critical", 1.8399 / std::sqrt(9.81 / 1.75), "1", positive(),
          "alternative to speed_rpm: drum speed as a fraction of critical, omega / sqrt(g/R)",
          [](const Scene& s) -> KeyValue { return s.speed_fraction_critical(); },
          [](Scene& s, const KeyValue& v) { s.mill.speed_rad_s = std::get<double>(v) * s.mill.critical_speed_rad_s(s.run.gravity_m_s2); })
          .alternative_to("mill.speed_rpm"));
  add(integer(M, "shell_staves", 72, "staves", between(8, kMaxStaves), "flat staves approximating the cylinder (inner faces at radius R)",
              MILLSIM_FIELD(mill.shell_staves)));
  add(number(M, "stave_thickness_m", 0.1, "m", positive(), "radial thickness of a stave", MILLSIM_FIELD(mill.stave_thickness_m)));

  // [mill.shell]
  const std::string H = "mill.shell";
  add(number(H, "thickness_m", 0.0, "m", at_least(0), "steel wall thickness of the shell (the vibration model's)", MILLSIM_FIELD(mill.shell.thickness_m))
          .when(has_vibration)
          .limits("<= mill.radius_m / 10; used with [outputs.vibration]")
          .note("automatic: shell_thickness_m (1 % of the diameter: 0.035 m for the paper's mill), src/scene/automatic_values.h"));
  add(number(H, "modulus_Pa", 2.06e11, "Pa", positive(), "Young's modulus of the shell steel", MILLSIM_FIELD(mill.shell.modulus_Pa)).when(has_vibration));
  add(number(H, "poisson", 0.3, "1", between(0, 0.49), "Poisson's ratio of the shell steel", MILLSIM_FIELD(mill.shell.poisson)).when(has_vibration));
  add(number(H, "density_kg_m3", 7850.0, "kg/m^3", positive(), "density of the shell steel", MILLSIM_FIELD(mill.shell.density_kg_m3)).when(has_vibration));
  add(number(H, "liner_mass_kg_m2", 470.0, "kg/m^2", at_least(0), "liner and lifters per area of shell, carried as mass only",
             MILLSIM_FIELD(mill.shell.liner_mass_kg_m2))
          .when(has_vibration));
  add(number(H, "damping_ratio", 0.02, "1", between(0, 0.99), "modal damping ratio of every shell mode", MILLSIM_FIELD(mill.shell.damping_ratio))
          .when(has_vibration));

  // [mill.liner]
  const std::string L = "mill.liner";
  add(choice(L, "kind", LinerKind::Bars,
             "the liner: lifter bars on the faceted shell (bars), a wave liner (wave), or a triangle mesh from an STL file (stl); wave and stl replace "
             "the staves (docs/liners.md)",
             MILLSIM_FIELD(mill.liner.kind)));
  add(integer(L, "lifters", 0, "bars", between(0, kMaxLifters), "rectangular lifter bars equally spaced round the shell",
              MILLSIM_FIELD(mill.liner.lifters))
          .when(bars_liner)
          .note("bare faceted shell"));
  add(number(L, "lifter_height_m", 0.0, "m", at_least(1e-4), "radial height of a bar above the shell surface",
             MILLSIM_FIELD(mill.liner.lifter_height_m))
          .when(has_lifters)
          .limits("<= mill.radius_m / 4; used when lifters > 0"));
  add(number(L, "lifter_width_m", 0.0, "m", positive(), "tangential width of a bar", MILLSIM_FIELD(mill.liner.lifter_width_m))
          .when(has_lifters)
          .limits("lifters x width <= 80 % of the shell circumference; used when lifters > 0"));
  add(integer(L, "wave_count", 0, "waves", between(1, kMaxLifters), "waves round the shell of the wave liner", MILLSIM_FIELD(mill.liner.wave_count))
          .when(wave_liner)
          .limits("used when kind = \"wave\""));
  add(number(L, "wave_amplitude_m", 0.0, "m", at_least(1e-4),
             "crest height of the wave liner above its troughs (troughs on the shell radius R; the profile R - A (1 - cos(n a)) / 2)",
             MILLSIM_FIELD(mill.liner.wave_amplitude_m))
          .when(wave_liner)
          .limits("<= mill.radius_m / 4; used when kind = \"wave\""));
  add(integer(L, "wave_segments", 16, "facets", between(4, 64), "flat facets per wave of the wave liner", MILLSIM_FIELD(mill.liner.wave_segments))
          .when(wave_liner));
  add(entry(L, "stl_file", KeyType::Text, "", std::string(), {},
            "the liner as an STL file (ASCII or binary): the drum's inner surface with its lifters, drum axis on x, normals (vertex order) into the "
            "drum; a relative name is taken from the folder of the scene file that gives it, or the current folder for --set",
            MILLSIM_FIELD(mill.liner.stl_file))
          .when(stl_liner)
          .limits("a closed, consistently wound mesh inside the shell radius (engine/liner_mesh.h); used when kind = \"stl\""));
  add(number(L, "stl_unit_m", 1.0, "m", positive(), "metres per unit of the STL file (0.001 for a file in millimetres)",
             MILLSIM_FIELD(mill.liner.stl_unit_m))
          .when(stl_liner));
  add(entry(L, "stl_checksum", KeyType::Text, "", std::string(), {},
            "FNV-1a 64 checksum of the STL file's bytes (16 hex digits): a file with another is refused; a run's resolved scene records it, so a "
            "resumed run or a kept study run does not continue on a changed liner",
            MILLSIM_FIELD(mill.liner.stl_checksum))
          .when(stl_liner)
          .note("not checked"));

  // [charge]
  const std::string C = "charge";
  add(number(C, "ball_load_kg", 38000.0, "kg", positive(), "steel ball load of the full mill", MILLSIM_FIELD(balls.load_kg))
          .limits("a static bed below the mill axis"));
  add(number(C, "ball_density_kg_m3", 7800.0, "kg/m^3", positive(), "steel density", MILLSIM_FIELD(balls.density_kg_m3)));
  add(number(C, "ball_bed_porosity", 0.40, "1", between(0, 0.9), "void fraction of the static ball bed", MILLSIM_FIELD(balls.bed_porosity)));
  add(number(C, "ball_diameter_min_m", 0.04, "m", positive(), "smallest diameter of the uniform (by number) distribution",
             MILLSIM_FIELD(balls.diameter_min_m))
          .when(uniform_balls));
  add(number(C, "ball_diameter_max_m", 0.06, "m", positive(), "largest diameter of the uniform (by number) distribution",
             MILLSIM_FIELD(balls.diameter_max_m))
          .when(uniform_balls)
          .limits(">= ball_diameter_min_m; <= mill.radius_m / 4"));
  add(entry(C, "ball_classes", KeyType::BallClasses, "", std::string(), {},
            "discrete ball classes [{diameter_m, mass_fraction}, ...] instead of ball_diameter_min_m/max_m", nullptr, nullptr)
          .note("none: uniform")
          .when(ball_classes)
          .limits("diameters <= mill.radius_m / 4"));
  add(entry(C, "ball_size_table", KeyType::SizeTable, "", std::string(), {},
            "the ball sizes as a cumulative table [[diameter_m, mass fraction finer], ...] (a make-up charge, a sieve analysis), "
            "instead of ball_diameter_min_m/max_m or ball_classes; docs/size_distributions.md",
            nullptr, nullptr)
          .note("none: uniform")
          .when(ball_table)
          .limits("diameters <= mill.radius_m / 4"));

  // [charge.coal]
  const std::string K = "charge.coal";
  add(number(
          K, "fill_pct", 0.0, "%", at_least(0), "coal fill level, the paper's Eq. (1): V_coal / (V_mill - V_ball)",
          [](const Scene& s) -> KeyValue { return 100 * s.coal.fill_fraction; },
          [](Scene& s, const KeyValue& v) { s.coal.fill_fraction = std::get<double>(v) / 100.0; })
          .required()
          .when(has_coal)
          .limits("a static bed below the mill axis"));
  add(number(K, "radius_m", 0.01, "m", positive(), "coal particle radius (one size)", MILLSIM_FIELD(coal.radius_m))
          .when(coal_one_size)
          .limits("<= mill.radius_m / 4"));
  add(entry(K, "size_table", KeyType::SizeTable, "", std::string(), {},
            "the coal sizes as a cumulative table [[diameter_m, mass fraction finer], ...] (a sieve analysis), instead of radius_m; "
            "docs/size_distributions.md",
            nullptr, nullptr)
          .note("none: one radius")
          .when(coal_table)
          .limits("diameters <= mill.radius_m / 2"));
  add(entry(K, "rosin_rammler", KeyType::RosinRammler, "", std::string(), {},
            "the coal sizes by Rosin-Rammler, mass finer than d = 1 - exp(-(d/d63)^n), cut to [diameter_min_m, diameter_max_m] in "
            "classes of equal diameter ratio, instead of radius_m; docs/size_distributions.md",
            nullptr, nullptr)
          .note("none: one radius")
          .when(coal_rosin_rammler)
          .limits("diameter_max_m <= mill.radius_m / 2"));
  add(number(K, "density_kg_m3", 1300.0, "kg/m^3", positive(), "coal particle density", MILLSIM_FIELD(coal.density_kg_m3)).when(has_coal));
  add(number(K, "bed_porosity", 0.40, "1", between(0, 0.9), "void fraction of the coal bed", MILLSIM_FIELD(coal.bed_porosity)).when(has_coal));
  add(choice(K, "placement", CoalPlacement::Stacked,
             "initial packing: stacked = coal on top of the balls (the paper's Eq. (1) bed); premixed = coal in a random "
             "choice of the gaps among the balls, through the whole ball bed (their loose lattice spread only if its gaps cannot hold it)",
             MILLSIM_FIELD(coal.placement))
          .when(has_coal));

  // [contact.<pair>]
  for (int i = 0; i < kPairTypeCount; ++i) {
    const auto t = static_cast<PairType>(i);
    const std::string P = std::string("contact.") + pair_type_name(t);
    const bool end = t == PairType::BallEnd || t == PairType::CoalEnd;
    add(number(
        P, "friction", end ? 0.0 : 0.5, "1", between(0, 1000), std::string("Coulomb sliding friction, ") + pair_meaning(t),
        [i](const Scene& s) -> KeyValue { return s.contact.pairs[i].friction; },
        [i](Scene& s, const KeyValue& v) { s.contact.pairs[i].friction = std::get<double>(v); }));
    add(number(
        P, "restitution", 0.3, "1", between(0, 1), std::string("normal coefficient of restitution, ") + pair_meaning(t),
        [i](const Scene& s) -> KeyValue { return s.contact.pairs[i].restitution; },
        [i](Scene& s, const KeyValue& v) { s.contact.pairs[i].restitution = std::get<double>(v); }));
    add(number(
        P, "rolling_friction_m", 0.0, "m", between(0, 10), std::string("rolling resistance lever arm (torque = lever x F_n), ") + pair_meaning(t),
        [i](const Scene& s) -> KeyValue { return s.contact.pairs[i].rolling_friction_m; },
        [i](Scene& s, const KeyValue& v) { s.contact.pairs[i].rolling_friction_m = std::get<double>(v); }));
  }

  // [materials.<material>]
  const auto material = [](Scene& s, int m) -> MaterialSpec& { return m == 0 ? s.materials.ball : m == 1 ? s.materials.coal : s.materials.liner; };
  const char* const material_meaning[] = {"the balls", "the coal", "the liner (shell staves, lifters and end walls)"};
  for (int m = 0; m < 3; ++m) {
    const std::string P = std::string("materials.") + (m == 0 ? "ball" : m == 1 ? "coal" : "liner");
    add(number(
            P, "youngs_modulus_Pa", kDefaultDemModulus_Pa, "Pa", between(1e3, 1e13),
            std::string("Young's modulus of ") + material_meaning[m] + " for the DEM's contact stiffness (a numerical modulus: docs/dem.md)",
            [m, material](const Scene& s) -> KeyValue { return material(const_cast<Scene&>(s), m).youngs_modulus_Pa; },
            [m, material](Scene& s, const KeyValue& v) { material(s, m).youngs_modulus_Pa = std::get<double>(v); })
            .when(dem_modulus));
    add(number(
            P, "poisson_ratio", 0.3, "1", between(0, 0.49), std::string("Poisson's ratio of ") + material_meaning[m],
            [m, material](const Scene& s) -> KeyValue { return material(const_cast<Scene&>(s), m).poisson_ratio; },
            [m, material](Scene& s, const KeyValue& v) { material(s, m).poisson_ratio = std::get<double>(v); })
            .when(dem_modulus));
  }

  // [engine]
  const std::string E = "engine";
  add(choice(E, "kind", EngineKind::Bullet, "physics engine: Bullet's rigid bodies or the spring-dashpot DEM", MILLSIM_FIELD(engine.kind)));
  Def dt = number(E, "dt_s", 0.0, "s", between(0, 0.05), "time step", MILLSIM_FIELD(engine.dt_s));
  dt.k.range.above_hi = "is far too large";
  add(dt.note("automatic: bullet_automatic_dt_s or dem_stable_dt_s, src/scene/automatic_values.h"));

  // [engine.bullet]
  const std::string B = "engine.bullet";
  add(integer(B, "solver_iterations", 0, "1", between(0, 10000), "sequential-impulse iterations per step",
              MILLSIM_FIELD(engine.bullet.solver_iterations))
          .note("automatic: bullet_solver_iterations, src/scene/automatic_values.h"));
  add(number(B, "coal_step_fraction", 0.25, "1", between(0.01, 1),
             "automatic step (bullet_automatic_dt_s): the part of the smallest coal radius the impact speed covers in a step",
             MILLSIM_FIELD(engine.bullet.coal_step_fraction)));
  add(number(B, "split_penetration_threshold_m", -0.002, "m", between(-1, 0), "split impulse below this (negative) penetration",
             MILLSIM_FIELD(engine.bullet.split_penetration_threshold_m)));
  add(number(B, "restitution_velocity_threshold_m_s", 0.05, "m/s", at_least(0), "impact speed: faster contacts get restitution and no Baumgarte push",
             MILLSIM_FIELD(engine.bullet.restitution_velocity_threshold_m_s)));
  add(number(B, "contact_breaking_threshold_m", 0.001, "m", between(0, 0.1), "Bullet's gContactBreakingThreshold",
             MILLSIM_FIELD(engine.bullet.contact_breaking_threshold_m)));
  add(number(B, "dbvt_margin_m", 0.005, "m", between(0, 0.1), "Bullet's gDbvtMargin", MILLSIM_FIELD(engine.bullet.dbvt_margin_m)));
  add(number(B, "erp", 0.2, "1", between(0, 1), "penetration correction rate per step (Baumgarte, and split impulse below the threshold)",
             MILLSIM_FIELD(engine.bullet.erp)));
  add(number(B, "split_turn_erp", 0.1, "1", between(0, 1), "rotational part of the split-impulse correction",
             MILLSIM_FIELD(engine.bullet.split_turn_erp)));
  add(number(B, "linear_slop_m", 0.0, "m", between(0, 0.01), "penetration left uncorrected", MILLSIM_FIELD(engine.bullet.linear_slop_m)));
  add(choice(B, "broadphase", Broadphase::Grid, "broadphase: sweep and prune, dynamic AABB tree, or uniform grid (millsim's: O(1) per body at any slice length)", MILLSIM_FIELD(engine.bullet.broadphase)));
  add(integer(B, "friction_directions", 2, "1", between(1, 2), "1 (Bullet's default, along the slip) or 2 (the whole tangent plane)",
              MILLSIM_FIELD(engine.bullet.friction_directions)));
  add(integer(B, "shell_segments", 24, "1", at_least(1), "kinematic bodies the shell is split into", MILLSIM_FIELD(engine.bullet.shell_segments))
          .limits("<= mill.shell_staves"));
  add(choice(B, "drum_velocity", DrumVelocity::Exact,
             "drum velocity in the contacts: omega set each step, or Bullet's own from the change of pose (for comparison)",
             MILLSIM_FIELD(engine.bullet.drum_velocity)));
  add(integer(B, "solver_domains", 1, "1", between(1, 64),
              "spatial domains the solver's sweeps are split into: 1 is Bullet's own order; d > 1 lets d threads sweep at once "
              "(the same state on any number of threads, another Gauss-Seidel order than 1)",
              MILLSIM_FIELD(engine.bullet.solver_domains)));
  add(integer(B, "threads", 0, "1", between(0, 256), "OpenMP threads of the solver (at most solver_domains of them run at once)",
              MILLSIM_FIELD(engine.bullet.threads))
          .note("all cores: bullet_threads, src/scene/automatic_values.h"));
  add(choice(B, "thread_policy", ThreadPolicy::Adaptive,
             "adaptive: each step runs on one thread or all, whichever the engine measures faster now (same result bit for bit); fixed: all",
             MILLSIM_FIELD(engine.bullet.thread_policy)));

  // [engine.dem]
  const std::string D = "engine.dem";
  add(choice(D, "contact_law", DemContactLaw::Linear,
             "normal force law: linear spring-dashpot, or Hertz-Mindlin (4/3 E* sqrt(R*) delta^1.5, Tsuji dashpot, Mindlin tangential stiffness 8 G* sqrt(R* delta))",
             MILLSIM_FIELD(engine.dem.contact_law)));
  add(choice(D, "stiffness", DemStiffness::Modulus,
             "linear law's normal stiffness: from [materials] and the radii (pi E* min(r)^2 / (r_i + r_j), a wall pi E* r), per pair type from "
             "contact_time_s, or stiffness_N_m for every contact (Hertz-Mindlin: modulus only)",
             MILLSIM_FIELD(engine.dem.stiffness))
          .when(dem_linear));
  add(number(D, "contact_time_s", 1e-3, "s", positive(), "stiffness = \"contact_time\": duration of a contact of mean-mass partners of any pair type",
             MILLSIM_FIELD(engine.dem.contact_time_s))
          .when([](const Scene& s) { return dem_linear(s) && s.engine.dem.stiffness == DemStiffness::ContactTime; }));
  add(number(D, "stiffness_N_m", 0.0, "N/m", at_least(0), "stiffness = \"constant\": the normal stiffness of every contact",
             MILLSIM_FIELD(engine.dem.stiffness_N_m))
          .when([](const Scene& s) { return dem_linear(s) && s.engine.dem.stiffness == DemStiffness::Constant; })
          .limits("> 0"));
  add(number(D, "tangential_ratio", 2.0 / 7.0, "1", between(0, 1), "linear law: tangential / normal stiffness k_t / k_n",
             MILLSIM_FIELD(engine.dem.tangential_ratio))
          .note("2/7")
          .when(dem_linear));
  add(number(D, "dt_fraction", 0.1, "1", between(1e-4, 0.5), "safe time step as a fraction of the shortest contact time",
             MILLSIM_FIELD(engine.dem.dt_fraction)));
  add(boolean(D, "allow_unstable_dt", false, "run even when dt exceeds the safe fraction (stability studies only)",
              MILLSIM_FIELD(engine.dem.allow_unstable_dt)));
  add(integer(D, "threads", 0, "1", between(0, 256), "OpenMP threads", MILLSIM_FIELD(engine.dem.threads))
          .note("all cores: dem_threads, src/scene/automatic_values.h"));
  add(choice(D, "thread_policy", ThreadPolicy::Adaptive,
             "adaptive: each step runs on one thread or all, whichever the engine measures faster now (same result bit for bit); fixed: all",
             MILLSIM_FIELD(engine.dem.thread_policy)));
  add(number(D, "skin_m", 0.0, "m", at_least(0), "Verlet-list skin", MILLSIM_FIELD(engine.dem.skin_m))
          .note("automatic: dem_skin_m (LIGGGHTS cases: liggghts_skin_m), src/scene/automatic_values.h")
          .limits("<= mill.radius_m / 2"));
  add(choice(D, "kernel", DemKernel::Auto,
             "auto: the contact law for four contacts at a time where the CPU can (dem_vector_kernel, src/scene/automatic_values.h); "
             "scalar: one at a time (same result bit for bit)",
             MILLSIM_FIELD(engine.dem.kernel)));

  // [outputs]
  const std::string O = "outputs";
  add(number(O, "timeseries_every_s", 0.01, "s", positive(), "interval of timeseries.csv rows and torque-balance checks",
             MILLSIM_FIELD(outputs.timeseries_every_s))
          .limits(">= the run's time step (engine.dt_s or the engine's automatic step)"));
  add(boolean(O, "settled_bed", false, "write settled_bed.msf, the charge at the end of settling, for other runs to start from (run.bed)",
              MILLSIM_FIELD(outputs.settled_bed)));
  add(number(O, "checkpoint_every_s", 0.0, "s", at_least(0),
             "interval of the restart file checkpoint.msc (also written at the end of settling); 0 = only on Ctrl-C/SIGTERM (millsim run --resume DIR continues)",
             MILLSIM_FIELD(outputs.checkpoint_every_s))
          .limits("0, or >= the run's time step (engine.dt_s or the engine's automatic step)"));
  add(number(O, "frames_every_s", 0.0, "s", at_least(0), "interval of particle frames (.msf + VTK)", MILLSIM_FIELD(outputs.frames_every_s))
          .note("none")
          .limits("0, or >= the run's time step (engine.dt_s or the engine's automatic step)"));
  add(boolean(O, "vtk", true, "also write ParaView files for every particle frame: particles and drum (.vtp), frames.pvd (docs/paraview.md)",
              MILLSIM_FIELD(outputs.vtk)));
  add(boolean(O, "particle_forces", false,
              "the engines measure each particle's contact force, normal-force sum and mean stress, written into every particle frame "
              "(.msf, VTK) beside its contact count; needs frames_every_s > 0 (docs/particle_fields.md)",
              MILLSIM_FIELD(outputs.particle_forces)));
  add(choice(O, "vtk_encoding", VtkEncoding::Binary, "VTK arrays as raw bytes (2.9 x smaller than ascii, 4-7 x faster to write) or as text",
             MILLSIM_FIELD(outputs.vtk_encoding)));
  add(boolean(O, "tracker", false, "outermost-ball tracker (flights.csv, ball_C.csv)", MILLSIM_FIELD(outputs.tracker)));
  add(choice(O, "tracker_contacts", TrackerContacts::CoalHolds,
             "coal_holds: a ball touching coal has not detached, and only a ball or the drum ends a flight; all: coal also ends a flight; "
             "balls_walls: coal does neither (the studies before 2026-12-24); docs/tracker.md",
             MILLSIM_FIELD(outputs.tracker_contacts)));
  add(boolean(O, "tracker_outer_layer", false,
              "also track the outermost ball layer (no ball outboard, so balls carried on coal count): flights_outer_layer.csv, outer_* "
              "measurements (docs/tracker.md)",
              MILLSIM_FIELD(outputs.tracker_outer_layer)));
  add(boolean(O, "profile", false, "charge profile (profile.csv, shoulder/toe)", MILLSIM_FIELD(outputs.profile)));
  add(boolean(O, "shell_impacts", false, "shell impact map (shell_impacts.csv, theta_peak_shell_deg)", MILLSIM_FIELD(outputs.shell_impacts)));
  add(boolean(O, "shell_sensor", false, "synthetic shell accelerometers (shell_sensor.csv, theta_peak_sensor_deg)",
              MILLSIM_FIELD(outputs.shell_sensor)));
  add(boolean(O, "collision_spectrum", false,
              "impact-energy spectra and dissipated power per pair type (collision_spectrum.csv, dissipation_W; docs/collision_spectrum.md)",
              MILLSIM_FIELD(outputs.collision_spectrum)));
  add(number(O, "collision_min_speed_m_s", 0.01, "m/s", at_least(0),
             "slowest normal approach speed counted as an impact (0.01: about g x a 1 ms contact, resting-contact chatter)",
             MILLSIM_FIELD(outputs.collision_min_speed_m_s)));

  // [outputs.snapshots]
  const std::string S = "outputs.snapshots";
  add(boolean(S, "enabled", true, "render PNG snapshots during the run", MILLSIM_FIELD(outputs.snapshots.enabled))
          .presence()
          .note("when the section is given"));
  add(number(S, "every_s", 0.1, "s", positive(), "simulated time between snapshots", MILLSIM_FIELD(outputs.snapshots.every_s))
          .when(has_snapshots)
          .limits(">= the run's time step (engine.dt_s or the engine's automatic step)"));
  add(integer(S, "width_px", 1280, "px", between(16, 8192), "image width", MILLSIM_FIELD(outputs.snapshots.width_px)).when(has_snapshots));
  add(integer(S, "height_px", 720, "px", between(16, 8192), "image height", MILLSIM_FIELD(outputs.snapshots.height_px)).when(has_snapshots));
  add(choice(S, "color", SnapshotColor::Species, "particle colouring", MILLSIM_FIELD(outputs.snapshots.color)).when(has_snapshots));
  add(number(S, "slab_m", 0.0, "m", at_least(0), "draw only particles with |x| < slab_m / 2", MILLSIM_FIELD(outputs.snapshots.slab_m))
          .note("all particles")
          .when(has_snapshots));
  add(boolean(S, "caption", true, "caption line with scene, fill, engine and time", MILLSIM_FIELD(outputs.snapshots.caption)).when(has_snapshots));

  // [outputs.vibration]
  const std::string V = "outputs.vibration";
  add(boolean(V, "enabled", true, "the elastic shell model and its accelerometers (docs/vibration.md)", MILLSIM_FIELD(outputs.vibration.enabled))
          .presence()
          .note("when the section is given"));
  add(number(V, "ceiling_hz", 1000.0, "Hz", positive(), "highest shell mode kept", MILLSIM_FIELD(outputs.vibration.ceiling_hz))
          .when(has_vibration)
          .limits("the sample interval (a whole number of engine steps) <= 1 / (2 ceiling)"));
  add(number(V, "sample_rate_hz", 0.0, "Hz", at_least(0), "samples per second of the shell model and its sensors",
             MILLSIM_FIELD(outputs.vibration.sample_rate_hz))
          .note("2.5 x ceiling_hz")
          .when(has_vibration));
  add(integer(V, "sensors", 8, "count", between(1, 360), "accelerometers equally spaced round the shell", MILLSIM_FIELD(outputs.vibration.sensors))
          .when(has_vibration));
  add(choice(V, "load", VibrationLoad::Slice,
             "slice: the slice's contacts load the shell where they are, the slice at slice_at; uniform: the slice's load stands for "
             "every slice, in phase along the whole mill (an upper bound)",
             MILLSIM_FIELD(outputs.vibration.load))
          .when(has_vibration));
  add(number(V, "slice_at", 0.5, "1", between(0, 1), "the slice's centre, and the sensors', as a fraction of the mill length from a head",
             MILLSIM_FIELD(outputs.vibration.slice_at))
          .when(has_vibration));
  add(number(V, "band_low_hz", 100.0, "Hz", positive(), "band-pass lower corner of the sensors", MILLSIM_FIELD(outputs.vibration.band_low_hz))
          .when(has_vibration)
          .limits("< band_high_hz"));
  add(number(V, "band_high_hz", 800.0, "Hz", positive(), "band-pass upper corner of the sensors", MILLSIM_FIELD(outputs.vibration.band_high_hz))
          .when(has_vibration)
          .limits("<= ceiling_hz"));
  add(number(V, "bin_deg", 1.0, "deg", between(0.1, 30), "angular bin of the RMS map", MILLSIM_FIELD(outputs.vibration.bin_deg))
          .when(has_vibration)
          .limits("divides 360"));
  add(number(V, "smoothing_sigma_deg", 3.0, "deg", at_least(0), "Gaussian smoothing of the RMS map", MILLSIM_FIELD(outputs.vibration.smoothing_sigma_deg))
          .when(has_vibration));
  add(number(V, "block_s", 0.5, "s", positive(), "block length of the peak angle's standard error", MILLSIM_FIELD(outputs.vibration.block_s))
          .when(has_vibration));
  add(number(V, "signal_s", 1.0, "s", at_least(0), "signal written to shell_vibration.csv from the window's start", MILLSIM_FIELD(outputs.vibration.signal_s))
          .when(has_vibration));
  add(integer(V, "psd_segment", 4096, "samples", between(16, 1 << 20), "samples per Welch segment of the spectra",
              MILLSIM_FIELD(outputs.vibration.psd_segment))
          .when(has_vibration)
          .limits("a power of two"));
  return keys;
}

#undef MILLSIM_FIELD

std::vector<SceneSection> build_sections() {
  std::vector<SceneSection> v = {
      {"", "the scene's title and its base scenes", {}},
      {"run", "times, seed, gravity, health checks and the bounds on the work of a run", {}},
      {"mill", "the drum: size, speed and shell facets", {}},
      {"mill.shell", "the shell's steel wall, for the vibration model", {}},
      {"mill.liner", "rectangular lifter bars on the shell", {}},
      {"charge", "the steel ball load", {}},
      {"charge.coal", "coal particles (no section: no coal)", [](Scene& s) { s.coal.present = true; }},
      {"contact", "contact coefficients per pair type", {}},
  };
  for (int i = 0; i < kPairTypeCount; ++i) {
    const auto t = static_cast<PairType>(i);
    v.push_back({std::string("contact.") + pair_type_name(t), pair_meaning(t), {}});
  }
  v.push_back({"materials", "elastic properties for the DEM's contact stiffness (Bullet's bodies are rigid)", {}});
  for (const char* m : {"ball", "coal", "liner"})
    v.push_back({std::string("materials.") + m,
                 m == std::string("liner") ? "the liner: shell staves, lifters and end walls" : std::string("the ") + (m == std::string("ball") ? "balls" : "coal"),
                 {}});
  v.push_back({"engine", "the physics engine and its time step", {}});
  v.push_back({"engine.bullet", "settings of the Bullet engine", {}});
  v.push_back({"engine.dem", "settings of the spring-dashpot DEM engine", {}});
  v.push_back({"outputs", "what a run writes besides summary.json", {}});
  v.push_back({"outputs.snapshots", "PNG snapshots during the run (no section: no renderer)", [](Scene& s) { s.outputs.snapshots.enabled = true; }});
  v.push_back({"outputs.vibration", "the elastic shell and its accelerometers (no section: none)", [](Scene& s) { s.outputs.vibration.enabled = true; }});
  return v;
}

}  // namespace

const std::vector<SceneKey>& scene_keys() {
  static const std::vector<SceneKey> keys = build_keys();
  return keys;
}

const std::vector<SceneSection>& scene_sections() {
  static const std::vector<SceneSection> sections = build_sections();
  return sections;
}

const SceneKey* find_scene_key(const std::string& dotted) {
  static const std::map<std::string, const SceneKey*> index = [] {
    std::map<std::string, const SceneKey*> m;
    for (const auto& k : scene_keys()) m[k.dotted()] = &k;
    return m;
  }();
  auto it = index.find(dotted);
  return it == index.end() ? nullptr : it->second;
}

const SceneKey& scene_key(const std::string& dotted) {
  const SceneKey* k = find_scene_key(dotted);
  if (!k) throw std::logic_error("scene_key: '" + dotted + "' is not in the scene schema");
  return *k;
}

// ---- Output -----------------------------------------------------------------

std::string scene_keys_markdown() {
  std::ostringstream o;
  o << "| section | key | type | default | unit | allowed | meaning |\n";
  o << "|---|---|---|---|---|---|---|\n";
  for (const auto& k : scene_keys()) {
    std::string def;
    if (k.required)
      def = "required";
    else if (k.type == KeyType::BallClasses || k.type == KeyType::SizeTable || k.type == KeyType::RosinRammler || k.type == KeyType::Include)
      def = k.def_note;
    else {
      def.append("`").append(format_value(k.def)).append("`");  // (not "`" + ...: GCC 12's -Wrestrict false positive)
      if (!k.def_note.empty()) def += " (" + k.def_note + ")";
    }
    std::string allowed = k.allowed();
    if (!k.limits.empty()) allowed += "; " + k.limits;
    o << "| " << (k.section.empty() ? "top" : "`[" + k.section + "]`") << " | `" << k.key << "` | " << key_type_name(k.type) << " | " << def << " | "
      << k.unit << " | " << allowed << " | " << k.meaning << " |\n";
  }
  return o.str();
}

std::string resolved_scene_keys(const Scene& s) {
  std::ostringstream o;
  std::string section = "";
  for (const auto& k : scene_keys()) {
    if (!k.alternative_to.empty() || k.type == KeyType::Include || !k.used_by(s)) continue;
    if (k.section != section) {
      section = k.section;
      o << "\n[" << section << "]\n";
    }
    std::string value;
    if (k.type == KeyType::BallClasses) {
      value = "[";
      for (size_t i = 0; i < s.balls.classes.size(); ++i)
        value += std::string(i ? ", " : "") + "{diameter_m = " + exact_number(s.balls.classes[i].diameter_m) +
                 ", mass_fraction = " + exact_number(s.balls.classes[i].mass_fraction) + "}";
      value += "]";
    } else if (k.type == KeyType::SizeTable) {
      const SizeTable& t = k.section == "charge" ? s.balls.size_table : s.coal.size_table;
      value = "[";
      for (size_t i = 0; i < t.size(); ++i)
        value += std::string(i ? ", " : "") + "[" + exact_number(t[i].diameter_m) + ", " + exact_number(t[i].cum_mass_fraction) + "]";
      value += "]";
    } else if (k.type == KeyType::RosinRammler) {
      const RosinRammlerSpec& r = s.coal.rosin_rammler;
      value = "{d63_m = " + exact_number(r.d63_m) + ", n = " + exact_number(r.n) + ", diameter_min_m = " + exact_number(r.diameter_min_m) +
              ", diameter_max_m = " + exact_number(r.diameter_max_m) + ", classes = " + std::to_string(r.classes) + "}";
    } else {
      const KeyValue v = k.get(s);
      if (const auto* d = std::get_if<double>(&v))
        value = exact_number(*d);
      else if (const auto* str = std::get_if<std::string>(&v))
        value = toml_string(*str);
      else
        value = format_value(v);
    }
    o << k.key << " = " << value << "  # ";
    if (!k.unit.empty() && k.unit != "1") o << k.unit << "; ";
    o << s.where(k.dotted()) << "\n";
  }
  return o.str();
}

}  // namespace millsim
