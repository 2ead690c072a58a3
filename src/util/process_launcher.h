// ProcessLauncher: runs a program in a child process and waits for it. The one way millsim starts a child
// (a sweep's `millsim run`, a bench row, the LIGGGHTS peer, gnuplot, ffmpeg): the program is exec'd directly
// (no shell, so no argument needs quoting), its output goes to a log file, into a string, or where this
// process's goes.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace millsim {

/// What to run, and where its output goes.
struct ProcessSpec {
  std::vector<std::string> argv;  ///< the program (looked up on PATH when it holds no '/') and its arguments
  std::vector<std::string> env;   ///< NAME=value added to this process's environment
  std::string cwd;                ///< the child's working directory ("": this process's); a relative log_path is taken from it
  std::string log_path;           ///< stdout and stderr into this file ("": stdout captured or inherited, stderr inherited)
  bool append_log = false;        ///< add to log_path instead of replacing it
  bool capture = false;           ///< stdout into ProcessResult::output (without log_path)
  /// While waiting, this process ignores SIGINT and SIGQUIT (as std::system does): a Ctrl-C reaches the
  /// child, which stops with a checkpoint, and the caller sees its exit status instead of dying first.
  bool shield_interrupts = false;
};

/// How the child ended.
struct ProcessResult {
  int exit_status = -1;  ///< the exit status (-1: killed by a signal)
  int term_signal = 0;   ///< the signal that killed it (0: it exited)
  std::string output;    ///< its stdout when captured
  /// The child was interrupted: it exited 130 or 143 (millsim's Ctrl-C and SIGTERM), or SIGINT or SIGTERM killed it.
  bool interrupted() const;
};

/// Starts spec.argv and waits for it. Throws RunError when it cannot be started.
ProcessResult launch_process(const ProcessSpec& spec);

/// A process launcher: launch_process, or a stand-in (tests).
using ProcessFn = std::function<ProcessResult(const ProcessSpec&)>;

/// The first file called `program` on PATH that this user may execute (what a shell would run), or "" when
/// there is none.
std::string find_on_path(const std::string& program);

/// The path of this program (/proc/self/exe), to start it again as a child. Throws RunError when unknown.
std::string self_executable();

}  // namespace millsim
