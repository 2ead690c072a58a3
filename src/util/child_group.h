// ChildGroup: the one process group of the children this process starts (a sweep's runs, a bench row,
// gnuplot, ffmpeg). The first child of a time when none runs leads a new group, the others join it, and the
// group lives as long as one member does (a member is reaped only under the group's lock, after it ended:
// the group a child joins cannot vanish under it). A signal this process receives is passed on to the
// whole group (forward_to_children, from run/interrupt's handler), which reaches every child and what each
// started; a terminal's Ctrl-C or a signal to this process's own group reaches the children through it
// alone, so each gets it once.
#pragma once

#include <sys/types.h>

#include <mutex>

namespace millsim {

/// Sends `sig` to the children's group, if any child runs. Async-signal-safe.
void forward_to_children(int sig);

/// The group's lock while one child is started (fork to registration). The first member makes this
/// process catch SIGINT, SIGTERM and SIGHUP while children run (run/interrupt.h: begin_child_signals).
class ChildStart {
 public:
  ChildStart();
  ~ChildStart();
  ChildStart(const ChildStart&) = delete;
  ChildStart& operator=(const ChildStart&) = delete;
  /// The group the child joins (0: it leads a new one, with its own pid as the group's id).
  pid_t group() const;
  /// The child `pid` is started (already in the group: it joined it itself before exec).
  void joined(pid_t pid);

 private:
  std::unique_lock<std::mutex> lock_;
  bool joined_ = false;
};

/// Waits for the member `pid` to end and reaps it; returns its wait status (waitpid's). When it was the
/// last member, the group is gone and this process's signal actions are its own again (a signal that came
/// while the children ran, with the default action here, is taken then: run/interrupt.h).
int reap_child(pid_t pid);

}  // namespace millsim
