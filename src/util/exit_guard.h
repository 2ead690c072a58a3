// The last line of defence of the millsim program: every exception becomes a message and an exit
// status, never an abort. Readers convert their own failures (std::filesystem, nlohmann::json,
// std::bad_alloc) into InputError naming the file; what still arrives here unexpected is a bug.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

namespace millsim {

/// Runs `body` and returns its exit status; an exception becomes a message on `err` and a status:
///   InputError -> 2 ("millsim: error: ..."), RunError -> 3 ("millsim: run failed: ..."),
///   std::filesystem::filesystem_error -> 2 (the path and the system's reason: always a file the user named),
///   anything else (std::bad_alloc, json, logic errors, non-std) -> 70 ("millsim: internal error: ...; please report it").
/// A process that was asked to stop (SIGINT, SIGTERM, SIGHUP: run/interrupt.h) exits 128 + the signal
/// whenever it ends as a stop would (status 0, 3, 129, 130 or 143, or a RunError: a child or a run the
/// signal stopped), saying so with how to continue ("PROGRAM: interrupted (SIGTERM) ...: run the same command
/// again"; after a status 0, that its outputs are written), never "run failed"; bad input (2), a bug (70)
/// and other statuses stay as they are.
int run_guarded(const std::function<int()>& body, std::ostream& err, const std::string& program = "millsim");

}  // namespace millsim
