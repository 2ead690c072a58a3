#include "util/plot.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "util/error.h"
#include "util/output.h"

extern char** environ;

namespace fs = std::filesystem;

namespace millsim {
namespace {

/// Runs a shell command line (/bin/sh -c) and returns its wait status (-1 if it could not start).
/// Unlike std::system, it leaves this process's signal handling alone: std::system ignores SIGINT and
/// SIGTERM while it waits, and a Ctrl-C that came while a run drew its figures would be lost (the run
/// ends, a sweep that should stop starts its next run). Here the handler sees it.
int run_shell_command(const std::string& cmd) {
  const char* argv[] = {"sh", "-c", cmd.c_str(), nullptr};
  pid_t pid = -1;
  if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return status;
}

}  // namespace

bool gnuplot_available() {
  // The first "gnuplot" on PATH that is an executable file (what the shell would run).
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string d; std::getline(dirs, d, ':');) {
    const fs::path p = fs::path(d.empty() ? "." : d) / "gnuplot";
    std::error_code ec;
    if (fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0) return true;
  }
  return false;
}

std::string gnuplot_png_terminal(int w, int h) {
  // UTF-8 text: labels carry θ, α and ° as they are (the scripts millsim writes are UTF-8).
  return "set encoding utf8\nset terminal pngcairo size " + std::to_string(w) + "," + std::to_string(h) + " font 'Sans,11'\n";
}

void run_gnuplot(const std::string& dir, const std::string& png_name, const std::string& script) {
  if (!gnuplot_available()) throw RunError("gnuplot not found: install the Debian package gnuplot-nox to make " + png_name);
  const std::string stem = fs::path(png_name).stem().string();
  const std::string tmp_png = png_name + ".tmp.png";
  // The kept script makes the figure by itself (`gnuplot fig.gp`); millsim points it at a temporary
  // name first so that a failed plot never leaves a figure that looks whole.
  write_file_atomic(join_path(dir, stem + ".gp"), "if (!exists(\"outfile\")) outfile = '" + png_name + "'\n" + script);
  const std::string log = stem + ".gp.log";
  const std::string cmd = "cd '" + dir + "' && gnuplot -e \"outfile='" + tmp_png + "'\" '" + stem + ".gp' 2> '" + log + "'";
  const int rc = run_shell_command(cmd);
  std::error_code ec;
  if (rc != 0 || !fs::exists(join_path(dir, tmp_png), ec)) {
    fs::remove(join_path(dir, tmp_png), ec);  // gnuplot may leave half a picture
    throw RunError("gnuplot failed making " + join_path(dir, png_name) + " (see " + join_path(dir, log) + ")");
  }
  fs::remove(join_path(dir, log), ec);
  fs::rename(join_path(dir, tmp_png), join_path(dir, png_name), ec);
  if (ec) throw RunError("cannot rename plot to " + png_name + ": " + ec.message());
}

}  // namespace millsim
