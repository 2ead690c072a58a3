// Helpers for tests that run the millsim program or write files: a shell runner that captures the output
// and exit status, and per-process temporary directories.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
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

/// Runs the millsim binary with the arguments.
inline Result run(const std::string& args) { return run_shell(std::string(MILLSIM_BINARY) + " " + args); }

/// A fresh (removed) path under the temporary directory, unique to the name and this process.
inline std::string temp_dir(const std::string& name) {
  std::filesystem::path d = std::filesystem::temp_directory_path() / ("millsim_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d.string();
}

}  // namespace millsim::test
