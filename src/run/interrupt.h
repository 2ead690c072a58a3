// Interrupts: SIGINT (Ctrl-C), SIGTERM (timeout, batch schedulers, docker stop) and SIGHUP (the terminal went
// away) ask the running loops to stop; a run then ends cleanly with what was measured marked partial and a
// checkpoint to resume from. The one handler of these signals also passes each on to the children this
// process started (util/child_group.h), so that a signal sent to a sweep reaches every run it launched.
//
// One request, one stop: a repeat of a signal within kRepeatWindowS of the first is the same request (GNU
// timeout sends its SIGTERM to the process and then to its process group). A later second signal stops at
// once: it is passed on to the children, and this process takes the signal's default action (it dies of
// it; its temporary files end in .tmp.<pid>).
#pragma once

#include <string>

namespace millsim {

/// A second signal this close to the first (s) is the same request, not a second one. s
inline constexpr double kRepeatWindowS = 0.25;

/// Installs the handler of SIGINT, SIGTERM and SIGHUP for the rest of this process (a SIGHUP that nohup
/// ignores stays ignored): interrupt_requested() is true once one was received, interrupt_signal() says
/// which (0: none). Idempotent.
void install_interrupt_handler();
bool interrupt_requested();
int interrupt_signal();
/// 128 + the signal received: 130 for SIGINT (Ctrl-C), 143 for SIGTERM, 129 for SIGHUP (SIGINT's when none).
int interrupted_exit_status();
/// "SIGINT", "SIGTERM" or "SIGHUP": the signal received (SIGINT's name when none).
std::string interrupt_signal_name();

/// While a process that has not installed the handler runs children: each of SIGINT, SIGTERM and SIGHUP
/// whose action is still the default is caught for as long as one child runs, and passed on to the
/// children. The first begin_child_signals() installs it, the matching last end_child_signals() restores
/// the defaults and, when one of those signals came meanwhile, takes its default action then (this process
/// dies of it after its children did). Calls are counted; the caller serialises them (util/child_group).
void begin_child_signals();
void end_child_signals();

}  // namespace millsim
