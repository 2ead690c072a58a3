#include "scene/scene_loader.h"

#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "scene/toml_guard.h"
#include "util/error.h"

namespace fs = std::filesystem;

namespace millsim {
namespace {

std::string location(const toml::source_region& src) {
  std::string path = src.path ? *src.path : std::string("<scene>");
  if (path.rfind("--set", 0) == 0) return path;  // "--set mill.radius_m": a value or section made on the command line
  return path + ":" + std::to_string(src.begin.line);
}

[[noreturn]] void fail_at(const std::string& where, const std::string& key, const std::string& what) {
  throw InputError(where + ": " + key + ": " + what);
}

// ---- Parsing and merging ---------------------------------------------------

toml::table parse_text(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    throw InputError(name + ":" + std::to_string(src.begin.line) + ": TOML syntax error: " + std::string(e.description()));
  }
}

/// Keys that say the same thing two ways: a file that sets one replaces the other inherited from its base.
const std::vector<std::vector<std::string>> kAlternatives = {
    {"radius_m", "diameter_m"},
    {"speed_rpm", "speed_frac_critical"},
    {"ball_classes", "ball_diameter_min_m"},
    {"ball_classes", "ball_diameter_max_m"},
};

/// Moves every node of `src` into `dst` (moving keeps each node's source location); tables merge
/// recursively, anything else replaces.
void merge_into(toml::table& dst, toml::table&& src) {
  for (auto&& [k, v] : src) {
    for (const auto& group : kAlternatives)
      for (const auto& a : group)
        if (a == k.str())
          for (const auto& b : group)
            if (b != a && !src.contains(b)) dst.erase(b);
    toml::node* existing = dst.get(k);
    if (existing && existing->is_table() && v.is_table()) {
      merge_into(*existing->as_table(), std::move(*v.as_table()));
      continue;
    }
    dst.insert_or_assign(k, std::move(v));
  }
}

toml::table load_tree(const std::string& text, const std::string& name, const fs::path& dir,
                      std::vector<std::string>& stack);

toml::table load_file_tree(const fs::path& path, std::vector<std::string>& stack, const std::string& from) {
  // Every filesystem call takes an error_code: a symlink loop or a name too long is a refusal, not a crash.
  std::error_code ec;
  const std::string shown = path.string();
  const std::string who = (from.empty() ? shown : from) + ": " + (from.empty() ? "scene file" : "include");
  const bool regular = fs::is_regular_file(path, ec);
  if (!regular)
    throw InputError(who + ": cannot open '" + shown + "'" + (ec ? " (" + ec.message() + ")" : std::string()) +
                     "; allowed: an existing TOML scene file");
  fs::path canon = fs::weakly_canonical(path, ec);
  if (ec) canon = path;
  for (const auto& s : stack)
    if (s == canon.string()) throw InputError(from + ": include: '" + shown + "' includes itself (cycle); allowed: a base scene that does not include this file");
  if (stack.size() >= size_t(kMaxIncludeDepth))
    throw InputError(from + ": include: '" + shown + "' is the " + std::to_string(stack.size() + 1) +
                     "th file of a chain of includes; allowed: at most " + std::to_string(kMaxIncludeDepth) + " files deep");
  const auto bytes = fs::file_size(path, ec);
  if (!ec && bytes > kMaxSceneBytes)
    throw InputError(who + ": '" + shown + "' is " + std::to_string(bytes) + " bytes; allowed: a scene file of at most " +
                     std::to_string(kMaxSceneBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  if (!in.good() && !in.eof()) throw InputError(who + ": cannot read '" + shown + "'; allowed: a readable TOML scene file");
  stack.push_back(canon.string());
  toml::table t = load_tree(buf.str(), shown, path.parent_path(), stack);
  stack.pop_back();
  return t;
}

toml::table load_tree(const std::string& text, const std::string& name, const fs::path& dir,
                      std::vector<std::string>& stack) {
  check_scene_text(text, name);
  toml::table top = parse_text(text, name);
  toml::table merged;
  if (toml::node* inc = top.get("include")) {
    const std::string where = location(inc->source());
    std::vector<std::string> files;
    if (auto s = inc->value<std::string>()) {
      files.push_back(*s);
    } else if (auto* arr = inc->as_array()) {
      for (auto& e : *arr) {
        auto s2 = e.value<std::string>();
        if (!s2) fail_at(where, "include", "expected a file name string or a list of them");
        files.push_back(*s2);
      }
    } else {
      fail_at(where, "include", "expected a file name string or a list of them");
    }
    for (const auto& f : files) {
      fs::path p = fs::path(f).is_absolute() ? fs::path(f) : dir / f;
      merge_into(merged, load_file_tree(p, stack, where));
    }
    top.erase("include");
  }
  merge_into(merged, std::move(top));
  return merged;
}

/// A section made by --set: an empty table whose source is "--set KEY", so messages about it say so.
toml::table set_section(const std::string& origin) {
  toml::table t = toml::parse("s = {}", origin);
  return std::move(*t.get("s")->as_table());
}

/// Applies one "a.b.c=value" override.
void apply_override(toml::table& root, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set: '" + kv + "': expected section.key=value");
  if (kv.find_first_of("\n\r") != std::string::npos)
    throw InputError("--set: '" + kv.substr(0, eq) + "': the value holds a line break; allowed: one TOML value on one line");
  const std::string key = kv.substr(0, eq);
  const std::string value = kv.substr(eq + 1);
  const std::string origin = "--set " + key;
  toml::table parsed;
  try {
    check_scene_text("v = " + value, origin);
    parsed = toml::parse("v = " + value, std::string("--set"));
  } catch (const toml::parse_error& e) {
    // Something that starts as a number, a list, a table or a quoted string but does not parse is refused:
    // taken as a string it would be reported as "wrong type: got a string" (99999999999999999999 overflows).
    const size_t first = value.find_first_not_of(" \t");
    if (first != std::string::npos && std::string("+-.0123456789[{\"'").find(value[first]) != std::string::npos)
      throw InputError("--set: " + key + ": '" + value + "' is not a TOML value (" + std::string(e.description()) +
                       "); allowed: a number (64-bit integers), true/false, a \"string\", a [list] or an {inline table}");
    // A bare word (engine.kind=dem) is taken as a string; it keeps the "--set" location.
    toml::table quoted;
    quoted.insert("v", value);
    std::ostringstream o;
    o << quoted;
    parsed = toml::parse(o.str(), std::string("--set"));
  }
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw InputError("--set: '" + kv + "': empty key part");
    parts.push_back(p);
    if (parts.size() > size_t(kMaxKeyParts))
      throw InputError("--set: '" + key.substr(0, 40) + "...': a key of more than " + std::to_string(kMaxKeyParts) +
                       " parts; allowed: sections nested at most " + std::to_string(kMaxKeyParts) + " deep");
  }
  if (key.back() == '.') throw InputError("--set: '" + kv + "': empty key part");
  toml::table* t = &root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* n = t->get(parts[i]);
    if (!n) {
      t->insert(parts[i], set_section(origin));
      n = t->get(parts[i]);
    }
    if (!n->is_table())
      throw InputError("--set: " + key + ": '" + parts[i] + "' is a value, not a section");
    t = n->as_table();
  }
  toml::node* v = parsed.get("v");
  // An override of one of two alternative keys replaces the other (--set mill.speed_rpm=... over a file
  // that gives speed_frac_critical).
  for (const auto& group : kAlternatives)
    for (const auto& k : group)
      if (k == parts.back())
        for (const auto& other : group)
          if (other != k) t->erase(other);
  t->insert_or_assign(parts.back(), std::move(*v));
}

// ---- Reading with key tracking ---------------------------------------------

struct Context {
  std::string top_name;                        // top file, for defaults' location
  std::map<std::string, std::string> located;  // dotted key -> "file:line"
};

/// Reads one table; remembers every key asked for, so that finish() can refuse the others.
class Reader {
 public:
  Reader(const toml::table* t, std::string path, Context& ctx) : t_(t), path_(std::move(path)), ctx_(ctx) {}

  bool present() const { return t_ != nullptr; }
  bool has(const char* key) {
    known_.insert(key);
    return t_ && t_->get(key);
  }
  std::string dotted(const char* key) const { return path_.empty() ? std::string(key) : path_ + "." + key; }
  std::string where(const char* key) const {
    const toml::node* n = t_ ? t_->get(key) : nullptr;
    if (n) return location(n->source());
    if (t_) return location(t_->source());
    return ctx_.top_name;
  }

  std::optional<double> number(const char* key, const char* unit) {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    if (auto d = n->value_exact<double>()) return *d;
    if (auto i = n->value_exact<int64_t>()) return static_cast<double>(*i);
    type_error(key, std::string("a number (") + unit + ")", *n);
  }
  double number(const char* key, double def, const char* unit) { return number(key, unit).value_or(def); }

  /// An integer of the full TOML range (64 bits).
  std::optional<int64_t> integer64(const char* key) {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    if (auto i = n->value_exact<int64_t>()) return *i;
    type_error(key, "an integer", *n);
  }
  /// An integer that fits an int (every int setting of a scene): 4294967332 is refused, not cut to 36.
  int integer(const char* key, int def) {
    const auto v = integer64(key);
    if (!v) return def;
    if (*v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max())
      fail_at(where(key), dotted(key), std::to_string(*v) + " does not fit an int; allowed: an integer from " +
                                           std::to_string(std::numeric_limits<int>::min()) + " to " +
                                           std::to_string(std::numeric_limits<int>::max()) + " (and the key's own range)");
    return static_cast<int>(*v);
  }

  bool boolean(const char* key, bool def) {
    const toml::node* n = node(key);
    if (!n) return def;
    if (auto b = n->value_exact<bool>()) return *b;
    type_error(key, "true or false", *n);
  }

  std::string string(const char* key, const std::string& def, std::initializer_list<const char*> allowed) {
    const toml::node* n = node(key);
    if (!n) return def;
    auto s = n->value_exact<std::string>();
    std::string list;
    for (const char* a : allowed) list += (list.empty() ? "\"" : ", \"") + std::string(a) + "\"";
    if (!s) type_error(key, "a string, one of " + list, *n);
    for (const char* a : allowed)
      if (*s == a) return *s;
    fail_at(where(key), dotted(key), "'" + *s + "' is not allowed; allowed: " + list);
  }

  std::string any_string(const char* key, const std::string& def) {
    const toml::node* n = node(key);
    if (!n) return def;
    auto v = n->value_exact<std::string>();
    if (!v) type_error(key, "a string", *n);
    return *v;
  }

  Reader table(const char* key) {
    const toml::node* n = node(key);
    if (n && !n->is_table()) type_error(key, "a section (table)", *n);
    return Reader(n ? n->as_table() : nullptr, dotted(key), ctx_);
  }

  const toml::array* array(const char* key) {
    const toml::node* n = node(key);
    if (n && !n->is_array()) type_error(key, "a list", *n);
    return n ? n->as_array() : nullptr;
  }

  /// Refuses any key that was not asked for.
  void finish() const {
    if (!t_) return;
    for (auto&& [k, v] : *t_) {
      if (known_.count(std::string(k.str()))) continue;
      std::string list;
      for (const auto& a : known_) list += (list.empty() ? "" : ", ") + a;
      fail_at(location(v.source()), dotted(std::string(k.str()).c_str()),
              "unknown key; allowed in [" + (path_.empty() ? std::string("top level") : path_) + "]: " + list);
    }
  }

  /// Records where a key was set under a (possibly different) canonical name, for validation messages.
  void locate(const char* key, const std::string& canonical) {
    if (t_ && t_->get(key)) ctx_.located[canonical] = where(key);
  }

 private:
  const toml::node* node(const char* key) {
    known_.insert(key);
    if (!t_) return nullptr;
    const toml::node* n = t_->get(key);
    if (n) ctx_.located[dotted(key)] = location(n->source());
    return n;
  }
  [[noreturn]] void type_error(const char* key, const std::string& expected, const toml::node& n) const {
    std::string got = n.is_string() ? "a string" : n.is_integer() ? "an integer" : n.is_floating_point() ? "a float"
                      : n.is_boolean() ? "a boolean" : n.is_table() ? "a section" : n.is_array() ? "a list" : "a date/time";
    fail_at(location(n.source()), dotted(key), "wrong type: got " + got + "; allowed: " + expected);
  }

  const toml::table* t_;
  std::string path_;
  Context& ctx_;
  std::set<std::string> known_;
};

void read_pair(Reader& contact, const char* name, PairCoefficients& p) {
  Reader r = contact.table(name);
  p.friction = r.number("friction", p.friction, "1");
  p.restitution = r.number("restitution", p.restitution, "1");
  p.rolling_friction_m = r.number("rolling_friction_m", p.rolling_friction_m, "m");
  r.finish();
}

Scene read_scene(const toml::table& root, Context& ctx) {
  Scene s = default_scene();
  Reader top(&root, "", ctx);
  s.title = top.any_string("title", "");

  // [run] first: gravity is needed to turn a fraction of critical speed into rad/s.
  Reader run = top.table("run");
  s.run.slice_length_m = run.number("slice_length_m", s.run.slice_length_m, "m");
  s.run.settle_s = run.number("settle_s", s.run.settle_s, "s");
  s.run.spinup_s = run.number("spinup_s", s.run.spinup_s, "s");
  s.run.startup_s = run.number("startup_s", s.run.startup_s, "s");
  s.run.duration_s = run.number("duration_s", s.run.duration_s, "s");
  {
    const int64_t seed = run.integer64("seed").value_or(static_cast<int64_t>(s.run.seed));
    if (seed < 0) fail_at(run.where("seed"), "run.seed", std::to_string(seed) + " is negative; allowed: an integer >= 0");
    s.run.seed = static_cast<uint64_t>(seed);
  }
  s.run.gravity_m_s2 = run.number("gravity_m_s2", s.run.gravity_m_s2, "m/s^2");
  s.run.on_health = run.string("on_health", "stop", {"stop", "warn"}) == "warn" ? HealthAction::Warn : HealthAction::Stop;
  s.run.max_overlap_rel = run.number("max_overlap_rel", s.run.max_overlap_rel, "1");
  s.run.max_particles = run.number("max_particles", s.run.max_particles, "particles");
  s.run.max_steps = run.number("max_steps", s.run.max_steps, "steps");
  run.finish();

  // [mill]
  Reader mill = top.table("mill");
  if (mill.has("radius_m") && mill.has("diameter_m"))
    fail_at(mill.where("diameter_m"), "mill.diameter_m", "both radius_m and diameter_m are given; allowed: one of them");
  if (auto r = mill.number("radius_m", "m")) s.mill.radius_m = *r;
  if (auto d = mill.number("diameter_m", "m")) {
    s.mill.radius_m = 0.5 * *d;
    mill.locate("diameter_m", "mill.radius_m");
  }
  s.mill.length_m = mill.number("length_m", s.mill.length_m, "m");
  if (mill.has("speed_rpm") && mill.has("speed_frac_critical"))
    fail_at(mill.where("speed_frac_critical"), "mill.speed_frac_critical",
            "both speed_rpm and speed_frac_critical are given; allowed: one of them");
  if (auto rpm = mill.number("speed_rpm", "r/min")) s.mill.speed_rad_s = *rpm * 2 * std::numbers::pi / 60;
  if (auto f = mill.number("speed_frac_critical", "1")) {
    s.mill.speed_rad_s = *f * s.mill.critical_speed_rad_s(s.run.gravity_m_s2);
    mill.locate("speed_frac_critical", "mill.speed_rpm");
  }
  s.mill.shell_staves = static_cast<int>(mill.integer("shell_staves", s.mill.shell_staves));
  s.mill.stave_thickness_m = mill.number("stave_thickness_m", s.mill.stave_thickness_m, "m");
  {
    Reader liner = mill.table("liner");
    s.mill.liner.lifters = static_cast<int>(liner.integer("lifters", s.mill.liner.lifters));
    s.mill.liner.lifter_height_m = liner.number("lifter_height_m", s.mill.liner.lifter_height_m, "m");
    s.mill.liner.lifter_width_m = liner.number("lifter_width_m", s.mill.liner.lifter_width_m, "m");
    liner.finish();
  }
  mill.finish();

  // [charge]
  Reader charge = top.table("charge");
  s.balls.load_kg = charge.number("ball_load_kg", s.balls.load_kg, "kg");
  s.balls.density_kg_m3 = charge.number("ball_density_kg_m3", s.balls.density_kg_m3, "kg/m^3");
  s.balls.bed_porosity = charge.number("ball_bed_porosity", s.balls.bed_porosity, "1");
  s.balls.diameter_min_m = charge.number("ball_diameter_min_m", s.balls.diameter_min_m, "m");
  s.balls.diameter_max_m = charge.number("ball_diameter_max_m", s.balls.diameter_max_m, "m");
  if (const toml::array* classes = charge.array("ball_classes")) {
    if (charge.has("ball_diameter_min_m") || charge.has("ball_diameter_max_m"))
      fail_at(charge.where("ball_classes"), "charge.ball_classes",
              "given together with ball_diameter_min_m/max_m; allowed: either a uniform range or classes");
    s.balls.use_classes = true;
    s.balls.classes.clear();
    for (size_t i = 0; i < classes->size(); ++i) {
      const toml::node& n = *classes->get(i);
      const std::string k = "charge.ball_classes[" + std::to_string(i) + "]";
      if (!n.is_table()) fail_at(location(n.source()), k, "expected {diameter_m = ..., mass_fraction = ...}");
      Reader c(n.as_table(), k, ctx);
      BallClass bc;
      auto d = c.number("diameter_m", "m");
      auto f = c.number("mass_fraction", "1");
      if (!d || !f) fail_at(location(n.source()), k, "needs both diameter_m and mass_fraction");
      bc.diameter_m = *d;
      bc.mass_fraction = *f;
      c.finish();
      s.balls.classes.push_back(bc);
    }
  }
  {
    Reader coal = charge.table("coal");
    if (coal.present()) {
      s.coal.present = true;
      auto fill = coal.number("fill_pct", "%");
      if (!fill) fail_at(coal.where("fill_pct"), "charge.coal.fill_pct", "missing; allowed: the fill level in percent, Eq. (1)");
      s.coal.fill_fraction = *fill / 100.0;
      s.coal.radius_m = coal.number("radius_m", s.coal.radius_m, "m");
      s.coal.density_kg_m3 = coal.number("density_kg_m3", s.coal.density_kg_m3, "kg/m^3");
      s.coal.bed_porosity = coal.number("bed_porosity", s.coal.bed_porosity, "1");
    }
    coal.finish();
  }
  charge.finish();

  // [contact.<pair>]
  Reader contact = top.table("contact");
  for (int i = 0; i < kPairTypeCount; ++i) read_pair(contact, pair_type_name(static_cast<PairType>(i)), s.contact.pairs[i]);
  contact.finish();

  // [engine]
  Reader engine = top.table("engine");
  s.engine.kind = engine.string("kind", "bullet", {"bullet", "dem"}) == "dem" ? EngineKind::Dem : EngineKind::Bullet;
  s.engine.dt_s = engine.number("dt_s", s.engine.dt_s, "s");
  {
    Reader b = engine.table("bullet");
    auto& bs = s.engine.bullet;
    bs.solver_iterations = static_cast<int>(b.integer("solver_iterations", bs.solver_iterations));
    bs.split_penetration_threshold_m = b.number("split_penetration_threshold_m", bs.split_penetration_threshold_m, "m");
    bs.restitution_velocity_threshold_m_s =
        b.number("restitution_velocity_threshold_m_s", bs.restitution_velocity_threshold_m_s, "m/s");
    bs.contact_breaking_threshold_m = b.number("contact_breaking_threshold_m", bs.contact_breaking_threshold_m, "m");
    bs.dbvt_margin_m = b.number("dbvt_margin_m", bs.dbvt_margin_m, "m");
    bs.erp = b.number("erp", bs.erp, "1");
    bs.split_turn_erp = b.number("split_turn_erp", bs.split_turn_erp, "1");
    bs.linear_slop_m = b.number("linear_slop_m", bs.linear_slop_m, "m");
    bs.wall_speculative = b.boolean("wall_speculative", bs.wall_speculative);
    bs.friction_directions = static_cast<int>(b.integer("friction_directions", bs.friction_directions));
    bs.broadphase = b.string("broadphase", bs.broadphase, {"sap", "dbvt"});
    bs.shell_segments = static_cast<int>(b.integer("shell_segments", bs.shell_segments));
    bs.drum_velocity = b.string("drum_velocity", bs.drum_velocity, {"exact", "derived"});
    b.finish();
    Reader d = engine.table("dem");
    auto& ds = s.engine.dem;
    ds.contact_time_s = d.number("contact_time_s", ds.contact_time_s, "s");
    ds.stiffness_N_m = d.number("stiffness_N_m", ds.stiffness_N_m, "N/m");
    ds.tangential_ratio = d.number("tangential_ratio", ds.tangential_ratio, "1");
    ds.dt_fraction = d.number("dt_fraction", ds.dt_fraction, "1");
    ds.allow_unstable_dt = d.boolean("allow_unstable_dt", ds.allow_unstable_dt);
    ds.threads = static_cast<int>(d.integer("threads", ds.threads));
    ds.skin_m = d.number("skin_m", ds.skin_m, "m");
    d.finish();
  }
  engine.finish();

  // [outputs]
  Reader out = top.table("outputs");
  auto& o = s.outputs;
  o.timeseries_every_s = out.number("timeseries_every_s", o.timeseries_every_s, "s");
  o.frames_every_s = out.number("frames_every_s", o.frames_every_s, "s");
  o.vtk = out.boolean("vtk", o.vtk);
  o.tracker = out.boolean("tracker", o.tracker);
  o.profile = out.boolean("profile", o.profile);
  o.shell_impacts = out.boolean("shell_impacts", o.shell_impacts);
  o.shell_sensor = out.boolean("shell_sensor", o.shell_sensor);
  {
    Reader snap = out.table("snapshots");
    if (snap.present()) {
      auto& sn = o.snapshots;
      sn.enabled = snap.boolean("enabled", true);
      sn.every_s = snap.number("every_s", sn.every_s, "s");
      sn.width_px = static_cast<int>(snap.integer("width_px", sn.width_px));
      sn.height_px = static_cast<int>(snap.integer("height_px", sn.height_px));
      sn.color = snap.string("color", sn.color, {"species", "speed"});
      sn.slab_m = snap.number("slab_m", sn.slab_m, "m");
      sn.caption = snap.boolean("caption", sn.caption);
    }
    snap.finish();
  }
  out.finish();
  top.finish();
  return s;
}

Scene finish_scene(toml::table&& merged, const std::string& name, const std::string& source_path,
                   const std::vector<std::string>& overrides) {
  for (const auto& kv : overrides) apply_override(merged, kv);
  Context ctx;
  ctx.top_name = name;
  Scene s = read_scene(merged, ctx);
  s.name = fs::path(name).stem().string();
  s.source_path = source_path;
  std::ostringstream o;
  o << toml::toml_formatter(merged, toml::toml_formatter::default_flags | toml::format_flags::relaxed_float_precision);
  s.resolved_toml = o.str();
  s.key_locations = ctx.located;
  validate_scene(s, [&](const std::string& key) {
    auto it = ctx.located.find(key);
    return it != ctx.located.end() ? it->second : name + " (default value)";
  });
  return s;
}

}  // namespace

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::vector<std::string> stack;
  toml::table merged = load_file_tree(path, stack, "");
  return finish_scene(std::move(merged), path, path, overrides);
}

Scene load_scene_text(const std::string& text, const std::string& name, const std::vector<std::string>& overrides,
                      const std::string& base_dir) {
  std::vector<std::string> stack;
  toml::table merged = load_tree(text, name, base_dir, stack);
  return finish_scene(std::move(merged), name, "", overrides);
}

}  // namespace millsim
