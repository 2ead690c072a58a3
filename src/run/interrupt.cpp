#include "run/interrupt.h"

#include <time.h>

#include <atomic>
#include <cerrno>
#include <csignal>

#include "util/child_group.h"

namespace millsim {
namespace {

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
std::atomic<int> g_signal{0};
std::atomic<long long> g_first_ns{0};  ///< when the first signal came (CLOCK_MONOTONIC). ns
/// The signals whose default action begin_child_signals replaced (1 << signal), and its depth.
int g_deferred = 0;
int g_depth = 0;

long long monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);  // async-signal-safe
  return (long long)t.tv_sec * 1000000000LL + t.tv_nsec;
}

void set_action(int sig, void (*handler)(int)) {
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sigaction(sig, &sa, nullptr);
}

extern "C" void on_signal(int sig) {
  const int saved_errno = errno;
  const long long now = monotonic_ns();
  int none = 0;
  if (g_signal.compare_exchange_strong(none, sig)) {
    g_first_ns.store(now);
    forward_to_children(sig);
  } else if (double(now - g_first_ns.load()) > kRepeatWindowS * 1e9) {
    // A second request: the children take it as theirs, and this process dies of it (the signal is blocked
    // while its handler runs: raised now, it is delivered with its default action when the handler returns).
    forward_to_children(sig);
    set_action(sig, SIG_DFL);
    raise(sig);
  }
  errno = saved_errno;
}

bool is_default(int sig) {
  struct sigaction old {};
  sigaction(sig, nullptr, &old);
  return !(old.sa_flags & SA_SIGINFO) && old.sa_handler == SIG_DFL;
}

}  // namespace

void install_interrupt_handler() {
  for (int sig : kSignals) {
    struct sigaction old {};
    sigaction(sig, nullptr, &old);
    if (sig == SIGHUP && !(old.sa_flags & SA_SIGINFO) && old.sa_handler == SIG_IGN) continue;  // nohup
    set_action(sig, on_signal);
    g_deferred &= ~(1 << sig);  // installed for good: end_child_signals leaves it
  }
}

bool interrupt_requested() { return g_signal.load() != 0; }
int interrupt_signal() { return g_signal.load(); }
int interrupted_exit_status() { return 128 + (g_signal.load() ? g_signal.load() : SIGINT); }

std::string interrupt_signal_name() {
  switch (g_signal.load()) {
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "SIGINT";
  }
}

void begin_child_signals() {
  if (g_depth++ > 0) return;
  for (int sig : kSignals)
    if (is_default(sig)) {
      g_deferred |= 1 << sig;
      set_action(sig, on_signal);
    }
}

void end_child_signals() {
  if (--g_depth > 0) return;
  const int deferred = g_deferred;
  g_deferred = 0;
  for (int sig : kSignals)
    if (deferred & (1 << sig)) set_action(sig, SIG_DFL);
  // A signal that came while the children ran, whose action here is the default: taken now.
  const int sig = g_signal.load();
  if (sig && (deferred & (1 << sig))) raise(sig);
}

}  // namespace millsim
