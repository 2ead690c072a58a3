#include "scene/scene_loader.h"

#include <toml++/toml.h>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "engine/liner_mesh.h"
#include "io/input_file.h"
#include "io/stl_file.h"
#include "scene/scene_schema.h"
#include "scene/toml_guard.h"
#include "util/error.h"
#include "util/hash.h"
#include "util/suggest.h"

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
/// The schema's alternatives (diameter_m for radius_m, ...), and ball_classes for the uniform range.
const std::vector<std::vector<std::string>>& alternatives() {
  static const std::vector<std::vector<std::string>> groups = [] {
    std::vector<std::vector<std::string>> g;
    for (const SceneKey& k : scene_keys())
      if (!k.alternative_to.empty()) g.push_back({k.alternative_to.substr(k.alternative_to.rfind('.') + 1), k.key});
    g.push_back({"ball_classes", "ball_diameter_min_m"});
    g.push_back({"ball_classes", "ball_diameter_max_m"});
    // The size distributions: each replaces the ways of saying sizes it stands for (docs/size_distributions.md).
    for (const char* other : {"ball_diameter_min_m", "ball_diameter_max_m", "ball_classes"}) g.push_back({"ball_size_table", other});
    g.push_back({"size_table", "radius_m"});
    g.push_back({"rosin_rammler", "radius_m"});
    g.push_back({"size_table", "rosin_rammler"});
    return g;
  }();
  return groups;
}

/// Moves every node of `src` into `dst` (moving keeps each node's source location); tables merge
/// recursively, anything else replaces.
void merge_into(toml::table& dst, toml::table&& src) {
  for (auto&& [k, v] : src) {
    for (const auto& group : alternatives())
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

toml::table load_tree(const std::string& text, const std::string& name, const fs::path& dir, std::vector<std::string>& stack);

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
    if (s == canon.string())
      throw InputError(from + ": include: '" + shown + "' includes itself (cycle); allowed: a base scene that does not include this file");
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

toml::table load_tree(const std::string& text, const std::string& name, const fs::path& dir, std::vector<std::string>& stack) {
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
  if (eq == std::string::npos || eq == 0) throw InputError("--set: '" + kv + "': expected section.key=value");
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
    if (!n->is_table()) throw InputError("--set: " + key + ": '" + parts[i] + "' is a value, not a section");
    t = n->as_table();
  }
  toml::node* v = parsed.get("v");
  // An override of one of two alternative keys replaces the other (--set mill.speed_rpm=... over a file
  // that gives speed_frac_critical).
  for (const auto& group : alternatives())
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

/// Reads one table; remembers every key asked for, so that finish() can refuse the others. Each read
/// returns nothing when the key is absent and refuses a value of the wrong type.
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

  std::optional<double> number(const char* key, const std::string& expected) {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    if (auto d = n->value_exact<double>()) return *d;
    if (auto i = n->value_exact<int64_t>()) return static_cast<double>(*i);
    type_error(key, expected, *n);
  }

  /// An integer of the full TOML range (64 bits).
  std::optional<int64_t> integer64(const char* key) {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    if (auto i = n->value_exact<int64_t>()) return *i;
    type_error(key, "an integer", *n);
  }
  /// An integer that fits an int (every int setting of a scene): 4294967332 is refused, not cut to 36.
  std::optional<int> integer(const char* key) {
    const auto v = integer64(key);
    if (!v) return std::nullopt;
    if (*v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max())
      fail_at(where(key), dotted(key),
              std::to_string(*v) + " does not fit an int; allowed: an integer from " + std::to_string(std::numeric_limits<int>::min()) + " to " +
                  std::to_string(std::numeric_limits<int>::max()) + " (and the key's own range)");
    return static_cast<int>(*v);
  }

  std::optional<bool> boolean(const char* key) {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    if (auto b = n->value_exact<bool>()) return *b;
    type_error(key, "true or false", *n);
  }

  /// A string; with `choices`, one of them ("'x' is not allowed; allowed: "a", "b"" otherwise).
  std::optional<std::string> string(const char* key, const std::string& expected, const std::vector<std::string>& choices,
                                    const std::string& allowed) {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    auto s = n->value_exact<std::string>();
    if (!s) type_error(key, expected, *n);
    if (choices.empty()) return *s;
    for (const auto& a : choices)
      if (*s == a) return *s;
    fail_at(where(key), dotted(key), "'" + *s + "' is not allowed; allowed: " + allowed);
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
              "unknown key" + did_you_mean(std::string(k.str()), std::vector<std::string>(known_.begin(), known_.end())) + "; allowed in [" +
                  (path_.empty() ? std::string("top level") : path_) + "]: " + list);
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
    std::string got = n.is_string()           ? "a string"
                      : n.is_integer()        ? "an integer"
                      : n.is_floating_point() ? "a float"
                      : n.is_boolean()        ? "a boolean"
                      : n.is_table()          ? "a section"
                      : n.is_array()          ? "a list"
                                              : "a date/time";
    fail_at(location(n.source()), dotted(key), "wrong type: got " + got + "; allowed: " + expected);
  }

  const toml::table* t_;
  std::string path_;
  Context& ctx_;
  std::set<std::string> known_;
};

/// The Readers of a scene's sections (scene_schema.h), each made from its parent's on first use.
class SectionReaders {
 public:
  SectionReaders(const toml::table& root, Context& ctx) {
    readers_.emplace("", std::make_unique<Reader>(&root, "", ctx));
    order_.push_back("");
  }
  Reader& at(const std::string& path) {
    auto it = readers_.find(path);
    if (it != readers_.end()) return *it->second;
    const auto dot = path.rfind('.');
    Reader& parent = at(dot == std::string::npos ? std::string() : path.substr(0, dot));
    const std::string name = dot == std::string::npos ? path : path.substr(dot + 1);
    auto r = std::make_unique<Reader>(parent.table(name.c_str()));
    Reader& ref = *r;
    readers_.emplace(path, std::move(r));
    order_.push_back(path);
    return ref;
  }
  /// Refuses the keys no section asked for, each section's before its parent's.
  void finish() const {
    for (auto it = order_.rbegin(); it != order_.rend(); ++it) readers_.at(*it)->finish();
  }

 private:
  std::map<std::string, std::unique_ptr<Reader>> readers_;
  std::vector<std::string> order_;  // creation order: parents before children
};

/// charge.ball_classes = [{diameter_m = ..., mass_fraction = ...}, ...]: replaces the uniform range.
void read_ball_classes(Reader& charge, Scene& s, Context& ctx) {
  const toml::array* classes = charge.array("ball_classes");
  if (!classes) return;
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
    auto d = c.number("diameter_m", "a number (m)");
    auto f = c.number("mass_fraction", "a number (1)");
    if (!d || !f) fail_at(location(n.source()), k, "needs both diameter_m and mass_fraction");
    c.finish();
    s.balls.classes.push_back(BallClass{*d, *f});
  }
}

/// Refuses key `name` (dotted: `dotted`) of a size distribution given beside any of `others`, the keys it
/// stands for.
void refuse_beside(Reader& r, const char* name, const std::string& dotted, std::initializer_list<const char*> others) {
  for (const char* o : others)
    if (r.has(o)) fail_at(r.where(name), dotted, std::string("given together with ") + o + "; allowed: one way of giving the sizes");
}

/// A cumulative size table [[diameter_m, cumulative mass fraction], ...] of the table's key `name` (dotted:
/// `dotted`), when given; refused next to any of `others` (the keys it stands for). Its values are checked
/// by validate_scene.
std::optional<SizeTable> read_size_table(Reader& r, const char* name, const std::string& dotted, std::initializer_list<const char*> others) {
  const toml::array* list = r.array(name);
  if (!list) return std::nullopt;
  refuse_beside(r, name, dotted, others);
  const std::string shape = "allowed: [diameter_m, cumulative mass fraction], two numbers";
  SizeTable t;
  for (size_t i = 0; i < list->size(); ++i) {
    const toml::node& n = *list->get(i);
    const std::string k = dotted + "[" + std::to_string(i) + "]";
    const toml::array* pair = n.as_array();
    if (!pair || pair->size() != 2) fail_at(location(n.source()), k, "not a pair of numbers; " + shape);
    double v[2];
    for (size_t j = 0; j < 2; ++j) {
      const toml::node& e = *pair->get(j);
      if (auto d = e.value_exact<double>())
        v[j] = *d;
      else if (auto q = e.value_exact<int64_t>())
        v[j] = double(*q);
      else
        fail_at(location(e.source()), k, "not a pair of numbers; " + shape);
    }
    t.push_back(SizePoint{v[0], v[1]});
  }
  r.locate(name, dotted);
  return t;
}

/// charge.coal.rosin_rammler = {d63_m, n, diameter_min_m, diameter_max_m, classes = 8}: replaces radius_m.
void read_rosin_rammler(Reader& coal, Scene& s) {
  if (!coal.has("rosin_rammler")) return;
  const std::string k = "charge.coal.rosin_rammler";
  Reader rr = coal.table("rosin_rammler");
  refuse_beside(coal, "rosin_rammler", k, {"radius_m", "size_table"});
  RosinRammlerSpec& r = s.coal.rosin_rammler;
  r.given = true;
  const auto d63 = rr.number("d63_m", "a number (m)"), n = rr.number("n", "a number (1)");
  const auto lo = rr.number("diameter_min_m", "a number (m)"), hi = rr.number("diameter_max_m", "a number (m)");
  const auto classes = rr.integer("classes");
  if (!d63 || !n || !lo || !hi) fail_at(coal.where("rosin_rammler"), k, "needs d63_m, n, diameter_min_m and diameter_max_m (classes is optional, 8)");
  rr.finish();
  r.d63_m = *d63, r.n = *n, r.diameter_min_m = *lo, r.diameter_max_m = *hi;
  if (classes) r.classes = *classes;
}

/// run.seed: any integer >= 0 of 64 bits.
std::optional<KeyValue> read_seed(Reader& r, const SceneKey& k) {
  const auto seed = r.integer64(k.key.c_str());
  if (!seed) return std::nullopt;
  if (*seed < 0) fail_at(r.where(k.key.c_str()), k.dotted(), std::to_string(*seed) + " is negative; allowed: an integer >= 0");
  return KeyValue(*seed);
}

/// The value of one key of the table as the file gives it (type checked), or nothing when it is absent.
std::optional<KeyValue> read_value(Reader& r, const SceneKey& k) {
  const char* name = k.key.c_str();
  switch (k.type) {
    case KeyType::Number:
      if (auto d = r.number(name, k.expected())) return KeyValue(*d);
      return std::nullopt;
    case KeyType::Integer:
      if (auto i = r.integer(name)) return KeyValue(std::int64_t(*i));
      return std::nullopt;
    case KeyType::Seed:
      return read_seed(r, k);
    case KeyType::Boolean:
      if (auto b = r.boolean(name)) return KeyValue(*b);
      return std::nullopt;
    case KeyType::Choice:
    case KeyType::Text:
      if (auto s = r.string(name, k.expected(), k.choices, k.allowed())) return KeyValue(*s);
      return std::nullopt;
    case KeyType::BallClasses:
    case KeyType::SizeTable:
    case KeyType::RosinRammler:
    case KeyType::Include:
      break;
  }
  return std::nullopt;
}

/// Reads one key of the table into the scene; a key that replaces another (diameter_m for radius_m) is
/// refused next to it and located under that key's name.
void read_key(Reader& r, const SceneKey& k, Scene& s, Context& ctx) {
  if (k.type == KeyType::BallClasses) return read_ball_classes(r, s, ctx);
  if (k.type == KeyType::RosinRammler) return read_rosin_rammler(r, s);
  if (k.type == KeyType::SizeTable) {
    if (k.section == "charge") {
      if (auto t = read_size_table(r, "ball_size_table", "charge.ball_size_table", {"ball_diameter_min_m", "ball_diameter_max_m", "ball_classes"}))
        s.balls.size_table = *t;
    } else if (auto t = read_size_table(r, "size_table", "charge.coal.size_table", {"radius_m"})) {
      s.coal.size_table = *t;
    }
    return;
  }
  if (k.type == KeyType::Include) return;  // resolved by load_tree before the keys are read
  const char* name = k.key.c_str();
  if (!k.alternative_to.empty()) {
    const std::string other = k.alternative_to.substr(k.alternative_to.rfind('.') + 1);
    if (r.has(other.c_str()) && r.has(name))
      fail_at(r.where(name), k.dotted(), "both " + other + " and " + k.key + " are given; allowed: one of them");
  }
  const auto v = read_value(r, k);
  if (!v) {
    if (k.required) fail_at(r.where(name), k.dotted(), "missing; allowed: " + k.allowed() + " (" + k.meaning + ")");
    return;
  }
  k.set(s, *v);
  if (!k.alternative_to.empty()) r.locate(name, k.alternative_to);
}

/// The scene the merged tree gives: every key of the table in its order, optional sections only when given,
/// then any key the table does not know refused.
Scene read_scene(const toml::table& root, Context& ctx) {
  Scene s = default_scene();
  SectionReaders readers(root, ctx);
  std::set<std::string> absent;  // optional sections the file does not give: their keys are not read
  for (const SceneSection& sec : scene_sections()) {
    Reader& r = readers.at(sec.path);  // every section is asked for, so that finish() knows it
    if (!sec.on_present) continue;
    if (r.present())
      sec.on_present(s);
    else
      absent.insert(sec.path);
  }
  for (const SceneKey& k : scene_keys())
    if (!absent.count(k.section)) read_key(readers.at(k.section), k, s, ctx);
  readers.finish();
  return s;
}

/// A liner file name as an absolute path: a relative one is taken from the folder of the file that gives it, from
/// the current folder when --set gives it, and from base_dir when the scene came as text.
std::string resolve_liner_file(const toml::table& merged, const std::string& file, const std::string& base_dir) {
  fs::path p(file);
  if (p.is_relative()) {
    const toml::node* n = merged.at_path("mill.liner.stl_file").node();
    const auto& src = n ? n->source().path : nullptr;
    const std::string origin = src ? *src : std::string();
    if (origin.rfind("--set", 0) == 0) {
      p = fs::current_path() / p;
    } else if (!base_dir.empty()) {
      p = fs::path(base_dir) / p;
    } else if (!origin.empty()) {
      p = fs::path(origin).parent_path() / p;
    }
  }
  return fs::absolute(p).lexically_normal().string();
}

/// mill.liner.kind = "stl": the file read and checked once, here (a bad mesh is bad input, refused before any run).
/// The absolute name replaces the given one in the scene and in its resolved text.
void load_liner_mesh(Scene& s, toml::table& merged, const std::string& base_dir, const std::string& where) {
  auto& L = s.mill.liner;
  if (L.stl_file.empty()) fail_at(where, "mill.liner.stl_file", "missing; allowed: an STL file name (kind = \"stl\" needs one)");
  L.stl_file = resolve_liner_file(merged, L.stl_file, base_dir);
  if (auto* liner = merged.at_path("mill.liner").as_table()) liner->insert_or_assign("stl_file", L.stl_file);
  const LinerMeshLimits lim = liner_mesh_limits(s);
  std::string checksum;  // of the bytes read_stl read: the file is read once
  try {
    L.mesh = std::make_shared<const LinerMesh>(make_liner_mesh(read_stl(L.stl_file, L.stl_unit_m, lim.max_triangles, &checksum), lim, L.stl_file));
  } catch (const InputError& e) {
    fail_at(where, "mill.liner.stl_file", e.what());
  }
  // The file's checksum: checked against the scene's when it gives one, and recorded in the resolved text.
  if (!L.stl_checksum.empty() && L.stl_checksum != checksum)
    fail_at(where, "mill.liner.stl_checksum",
            "'" + L.stl_checksum + "' is not the checksum of " + L.stl_file + " (" + checksum +
                "): the file changed since the scene recorded it; allowed: the file's checksum, or no stl_checksum");
  L.stl_checksum = checksum;
  if (auto* liner = merged.at_path("mill.liner").as_table()) liner->insert_or_assign("stl_checksum", L.stl_checksum);
}

Scene finish_scene(toml::table&& merged, const std::string& name, const std::string& source_path, const std::vector<std::string>& overrides,
                   const std::string& base_dir) {
  for (const auto& kv : overrides) apply_override(merged, kv);
  Context ctx;
  ctx.top_name = name;
  Scene s = read_scene(merged, ctx);
  s.name = fs::path(name).stem().string();
  s.source_path = source_path;
  auto where = [&](const std::string& key) {
    auto it = ctx.located.find(key);
    return it != ctx.located.end() ? it->second : name + " (default value)";
  };
  s.key_locations = ctx.located;
  validate_scene(s, where);
  // The liner file after the scene's own checks (its limits need a valid mill), before the resolved text (which
  // records the file's absolute name and checksum).
  if (s.mill.liner.kind == LinerKind::Stl) load_liner_mesh(s, merged, base_dir, where("mill.liner.stl_file"));
  std::ostringstream o;
  o << toml::toml_formatter(merged, toml::toml_formatter::default_flags | toml::format_flags::relaxed_float_precision);
  s.resolved_toml = o.str();
  return s;
}

}  // namespace

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::vector<std::string> stack;
  toml::table merged = load_file_tree(path, stack, "");
  return finish_scene(std::move(merged), path, path, overrides, "");
}

Scene load_scene_text(const std::string& text, const std::string& name, const std::vector<std::string>& overrides, const std::string& base_dir) {
  std::vector<std::string> stack;
  toml::table merged = load_tree(text, name, base_dir, stack);
  return finish_scene(std::move(merged), name, "", overrides, base_dir);
}

}  // namespace millsim
