// Interrupts: SIGINT (Ctrl-C) and SIGTERM (timeout, batch schedulers, docker stop) ask the running loops to
// stop; a run then ends cleanly with what was measured marked partial and a checkpoint to resume from.
#pragma once

namespace millsim {

/// Installs a SIGINT and SIGTERM handler that asks running loops to stop; interrupt_requested() is true
/// once either was received, interrupt_signal() says which (0: none).
void install_interrupt_handler();
bool interrupt_requested();
int interrupt_signal();
/// 128 + the signal received: 130 for SIGINT (Ctrl-C), 143 for SIGTERM.
int interrupted_exit_status();

}  // namespace millsim
