// Error types. Three tiers, as in Jolt: assert() for programmer mistakes, InputError for bad input
// (scene files, command-line values; exit status 2), RunError for numerical trouble met while simulating
// (exit status 3), OutputError for a file that cannot be written (3), ToolError for an external tool that
// failed (5). Messages name the file, key and what is allowed. Any other exception reaching main is
// a bug: exit status 70 with "internal error" (util/exit_guard.h).
#pragma once

#include <stdexcept>
#include <string>

namespace millsim {

/// Bad input: a scene key, a command-line option or a file. The message is complete
/// ("file:line: key: what is wrong; allowed: ..."), ready to print.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

/// Numerical or physical trouble during a run (non-finite values, escaped particles, energy blow-up).
class RunError : public std::runtime_error {
 public:
  explicit RunError(const std::string& what) : std::runtime_error(what) {}
};

/// A file millsim could not write (a full disk, a folder removed under it): exit status 3 like a RunError,
/// but not a failure of the run. The message names the file and the reason ("No space left on device").
class OutputError : public RunError {
 public:
  explicit OutputError(const std::string& what) : RunError(what) {}
};

/// An external tool millsim started for an output failed (ffmpeg or ImageMagick's convert for an animation,
/// gnuplot for a figure): exit status 5, not a failure of the run. The message names the tool, how it ended
/// and what it said.
class ToolError : public RunError {
 public:
  explicit ToolError(const std::string& what) : RunError(what) {}
};

/// Exit statuses of the millsim program.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInput = 2;
inline constexpr int kExitRun = 3;
inline constexpr int kExitNotResolved = 4;    ///< crosscheck: no metric failed, but one's interval straddles its tolerance
inline constexpr int kExitTool = 5;           ///< an external tool (ffmpeg, convert, gnuplot) failed making an output
inline constexpr int kExitInternal = 70;      ///< a bug: an exception millsim did not expect (EX_SOFTWARE)
inline constexpr int kExitInterrupted = 130;  ///< 128 + SIGINT (Ctrl-C)
inline constexpr int kExitTerminated = 143;   ///< 128 + SIGTERM (timeout, batch schedulers, docker stop)

}  // namespace millsim
