#include "app/cli_util.h"

#include <cmath>
#include <thread>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "run/sweep.h"
#include "util/error.h"
#include "util/format.h"
#include "util/output.h"
#include "util/progress.h"
#include "util/suggest.h"

namespace fs = std::filesystem;

namespace millsim::app {

bool parse_command(cxxopts::Options& opts, int argc, char** argv, cxxopts::ParseResult& r) {
  opts.add_options()("h,help", "print this help");
  try {
    r = opts.parse(argc, argv);
  } catch (const cxxopts::exceptions::no_such_option& e) {
    // "Option 'NAME' does not exist" (typographic quotes): the nearest long option, for a slip like --engin.
    const std::string what = e.what(), open = "\u2018", close = "\u2019";
    const size_t a = what.find(open), b = what.find(close, a == std::string::npos ? 0 : a);
    const std::string name = a != std::string::npos && b != std::string::npos ? what.substr(a + open.size(), b - a - open.size()) : "";
    std::vector<std::string> names;
    for (const auto& g : opts.groups())
      for (const auto& o : opts.group_help(g).options)
        for (const auto& l : o.l)
          if (l.size() > 1 && l != "scene") names.push_back(l);  // SCENE is positional, never --scene
    throw InputError(opts.program() + ": " + what + (name.size() > 1 ? did_you_mean(name, names, "--") : std::string()) + " (see " + opts.program() +
                     " --help)");
  } catch (const cxxopts::exceptions::exception& e) {
    throw InputError(opts.program() + ": " + e.what() + " (see " + opts.program() + " --help)");
  }
  if (!r.count("help")) return true;
  std::cout << opts.help() << std::endl;
  return false;
}

std::string text_arg(const cxxopts::ParseResult& r, const std::string& name) { return r.count(name) ? r[name].as<std::string>() : std::string(); }

void add_scene_option(cxxopts::Options& opts, const std::string& help) {
  opts.add_options()("scene", help, cxxopts::value<std::string>());
  opts.parse_positional({"scene"});
  opts.positional_help("SCENE");
}

std::string scene_arg(const cxxopts::ParseResult& r, const std::string& program, const std::string& example) {
  if (!r.count("scene")) throw InputError(program + ": no SCENE given; allowed: a scene file such as " + example);
  return resolve_scene_path(r["scene"].as<std::string>());
}

void add_set_option(cxxopts::Options& opts, const std::string& help) { opts.add_options()("set", help, cxxopts::value<std::vector<std::string>>()); }

std::vector<std::string> set_args(const cxxopts::ParseResult& r) {
  if (!r.count("set")) return {};
  return r["set"].as<std::vector<std::string>>();
}

void add_engine_option(cxxopts::Options& opts, const std::string& help, const std::string& default_value) {
  auto v = cxxopts::value<std::string>();
  if (!default_value.empty()) v->default_value(default_value);  // none: read with text_arg, the help says what stands in
  opts.add_options()("engine", help, v);
}

void add_out_option(cxxopts::Options& opts, const std::string& help, const std::string& default_dir) {
  auto v = cxxopts::value<std::string>();
  if (!default_dir.empty()) v->default_value(default_dir);
  opts.add_options()("out", help, v);
}

std::string out_arg(const cxxopts::ParseResult& r, const std::string& program, const char* what) {
  if (!r.count("out") && !r["out"].has_default()) throw InputError(program + ": --out: missing; allowed: " + what);
  const std::string dir = r["out"].as<std::string>();
  if (dir.empty()) throw InputError(program + ": --out: empty; allowed: " + what);
  return dir;
}

void add_quiet_option(cxxopts::Options& opts) {
  opts.add_options()("quiet", "no progress on stderr (progress line, per-run lines), even on a terminal");
}

bool quiet(const cxxopts::ParseResult& r) { return r.count("quiet") > 0; }

bool progress_line(const cxxopts::ParseResult& r) { return !quiet(r) && ProgressBar::stderr_is_terminal(); }

EngineKind parse_engine(const std::string& name, const std::string& option) {
  if (name == "bullet") return EngineKind::Bullet;
  if (name == "dem") return EngineKind::Dem;
  throw InputError(option + ": '" + name + "' is not allowed; allowed: bullet, dem");
}

std::vector<EngineKind> parse_engine_list(const std::string& text, const std::string& option) {
  std::vector<EngineKind> out;
  for (const auto& e : parse_list(text)) out.push_back(parse_engine(e, option));
  return out;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& option, const NumberListRule& rule) {
  std::vector<double> out;
  if (text.empty() && rule.allow_empty) return out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      size_t used = 0;
      out.push_back(std::stod(item, &used));
      if (used != item.size() || !std::isfinite(out.back())) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(option + ": '" + item + "' " + rule.refusal + "; allowed: " + rule.allowed);
    }
    if (!(out.back() >= rule.lo && out.back() <= rule.hi))
      throw InputError(option + ": '" + item + "' " + rule.refusal + "; allowed: " + rule.allowed);
  }
  if (out.empty()) throw InputError(option + ": empty list; allowed: " + rule.allowed);
  return out;
}

std::vector<std::string> parse_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

void require_option(const cxxopts::ParseResult& r, const std::string& name, const std::string& program, const std::string& allowed) {
  if (!r.count(name)) throw InputError(program + ": --" + name + ": missing; allowed: " + allowed);
}

std::string command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

std::string scenes_dir() {
  if (const char* env = std::getenv("MILLSIM_SCENES")) return env;
  std::error_code ec;
  if (fs::is_directory("scenes/paper", ec)) return "scenes";
  return std::string(MILLSIM_SOURCE_DIR) + "/scenes";
}

std::string resolve_scene_path(const std::string& path) {
  std::error_code ec;  // a symlink loop or an over-long name: load_scene reports it
  if (path.empty() || fs::exists(path, ec) || ec) return path;
  const std::string alt = scenes_dir() + "/" + path;
  if (fs::exists(alt, ec)) return alt;
  return path;  // load_scene reports the missing file
}

void add_bed_option(cxxopts::Options& opts) {
  opts.add_options()("own-beds", "every run settles its own charge (default: runs of the same mill, charge and contact laws start from one bed, settled once by the DEM engine, kept in DIR/beds)");
}

SweepOptions sweep_args(const cxxopts::ParseResult& r, const std::string& dir, int jobs) {
  SweepOptions o;
  o.jobs = jobs;
  o.quiet = quiet(r);
  o.restart = r.count("restart") > 0;
  if (!r.count("own-beds")) o.beds_dir = join_path(dir, "beds");
  return o;
}

int jobs_arg(const cxxopts::ParseResult& r) {
  const int jobs = r["jobs"].as<int>();
  if (jobs < 0) throw InputError("--jobs: must be >= 0");
  return jobs == 0 ? int(std::max(1u, std::thread::hardware_concurrency())) : jobs;
}

}  // namespace millsim::app
