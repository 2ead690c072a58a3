// Helpers for tests that run the millsim program or write files: a shell runner that captures the output
// and exit status, and per-process temporary directories.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace millsim::test {

struct Result {
  int status;
  std::string output;  // stdout and stderr
};

inline Result run_shell(const std::string& cmd_line) {
  const std::string cmd = cmd_line + " 2>&1";
  Result r{-1, ""};
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

/// The whole file as bytes ("" when it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// The text of a generated block in a document: the lines after the line that holds "<!-- NAME:begin" and
/// before "<!-- NAME:end -->" ("" with `found` false when either marker is missing).
inline std::string marked_block(const std::string& text, const std::string& name, bool* found = nullptr) {
  const size_t b = text.find("<!-- " + name + ":begin"), e = text.find("<!-- " + name + ":end -->");
  const size_t start = b == std::string::npos ? b : text.find('\n', b);
  const bool ok = b != std::string::npos && e != std::string::npos && start != std::string::npos && start + 1 <= e;
  if (found) *found = ok;
  return ok ? text.substr(start + 1, e - start - 1) : std::string();
}

/// Whether the command's output holds `s`.
inline bool has(const Result& r, const std::string& s) { return r.output.find(s) != std::string::npos; }

/// The lab mill's scene (scenes/lab/lab_mill.toml): the tests' small real mill.
inline const std::string kLabScene = MILLSIM_SCENES_DIR "/lab/lab_mill.toml";

/// `millsim run` options for a very short, quiet DEM run: settle 0.02 s, then turn `duration_s` at full speed
/// (no start-up window, no spin-up).
inline std::string short_dem_run_args(const std::string& duration_s) {
  return " --engine dem --set run.settle_s=0.02 --set run.startup_s=0 --set run.spinup_s=0 --set run.duration_s=" + duration_s + " --quiet";
}

/// Runs the millsim binary with the arguments.
inline Result run(const std::string& args) { return run_shell(std::string(MILLSIM_BINARY) + " " + args); }

/// A fresh (removed) path under the temporary directory, unique to the name and this process.
inline std::string temp_dir(const std::string& name) {
  std::filesystem::path d = std::filesystem::temp_directory_path() / ("millsim_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d.string();
}

}  // namespace millsim::test
