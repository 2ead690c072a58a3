// ProcessLauncher: runs a program in a child process and waits for it. The one way millsim starts a child
// (a sweep's `millsim run`, a bench row, the LIGGGHTS peer, gnuplot, ffmpeg): the program is exec'd directly
// (no shell, so no argument needs quoting), its output goes to a log file, into a string, or where this
// process's goes; its input is /dev/null.
//
// No child outlives this process, or goes on when it is told to stop: every child is in the one process
// group of this process's children (util/child_group.h), to which SIGINT, SIGTERM and SIGHUP received here
// are passed on (run/interrupt.h; where this process has not installed the handler, its default action is
// taken once its children have ended); a child is sent SIGTERM when the thread that started it ends
// (this process exits, aborts or is killed, even by SIGKILL); and it is always reaped, on every path out
// of launch_process (an exception tells it to stop and waits for it).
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
  /// A child that stops cleanly on a signal (a sweep's `millsim run`): not started once this process has
  /// been asked to stop, reported then as stopped by that signal. (Every child gets the signals this
  /// process receives, and the caller sees its exit status: see above.)
  bool not_after_stop = false;
};

/// How the child ended.
struct ProcessResult {
  int exit_status = -1;  ///< the exit status (-1: killed by a signal)
  int term_signal = 0;   ///< the signal that killed it (0: it exited)
  std::string output;    ///< its stdout when captured
  /// The child was interrupted: it exited 130, 143 or 129 (millsim's Ctrl-C, SIGTERM and SIGHUP), or SIGINT,
  /// SIGTERM or SIGHUP killed it (or it was not started after one: not_after_stop).
  bool interrupted() const;
};

/// Starts spec.argv and waits for it. Throws RunError when it cannot be started (not found, not
/// executable, its log or working directory refused), with no child left.
ProcessResult launch_process(const ProcessSpec& spec);

/// A process launcher: launch_process, or a stand-in (tests).
using ProcessFn = std::function<ProcessResult(const ProcessSpec&)>;

/// The first file called `program` on PATH that this user may execute (what a shell would run), or "" when
/// there is none.
std::string find_on_path(const std::string& program);

/// The end of a launched process's log (ProcessSpec::log_path): its last `max_chars` characters ("..." before
/// them when cut), trailing blank lines dropped, on one line when `one_line`; "" when it said nothing or the log
/// cannot be read. For the message of a tool that failed.
std::string log_tail(const std::string& path, size_t max_chars, bool one_line);

/// The path of this program (/proc/self/exe), to start it again as a child. Throws RunError when unknown.
std::string self_executable();

}  // namespace millsim
