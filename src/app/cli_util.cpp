#include "app/cli_util.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "util/error.h"

namespace fs = std::filesystem;

namespace millsim::app {

cxxopts::ParseResult parse_or_throw(cxxopts::Options& opts, int argc, char** argv) {
  try {
    return opts.parse(argc, argv);
  } catch (const cxxopts::exceptions::exception& e) {
    throw InputError(opts.program() + ": " + e.what() + " (see " + opts.program() + " --help)");
  }
}

std::string required_out(const cxxopts::ParseResult& r, const std::string& program, const char* what) {
  if (!r.count("out")) throw InputError(program + ": --out: missing; allowed: " + what);
  const std::string dir = r["out"].as<std::string>();
  if (dir.empty()) throw InputError(program + ": --out: empty; allowed: " + what);
  return dir;
}

bool handle_help(const cxxopts::Options& opts, const cxxopts::ParseResult& r) {
  if (!r.count("help")) return false;
  std::cout << opts.help() << std::endl;
  return true;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& option) {
  std::vector<double> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      size_t used = 0;
      out.push_back(std::stod(item, &used));
      if (used != item.size() || !std::isfinite(out.back())) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(option + ": '" + item + "' is not a finite number; allowed: a comma-separated list such as 0,5,10,15");
    }
  }
  if (out.empty()) throw InputError(option + ": empty list; allowed: a comma-separated list such as 0,5,10,15");
  return out;
}

std::vector<std::string> parse_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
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

}  // namespace millsim::app
