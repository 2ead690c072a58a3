#include "run/interrupt.h"

#include <atomic>
#include <csignal>

namespace millsim {
namespace {
std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) { g_signal.store(sig); }
}  // namespace

void install_interrupt_handler() {
  // SA_RESETHAND: a second signal takes its default action and kills at once (its temporary files end in
  // .tmp.<pid>).
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}
bool interrupt_requested() { return g_signal.load() != 0; }
int interrupt_signal() { return g_signal.load(); }
int interrupted_exit_status() { return 128 + (g_signal.load() ? g_signal.load() : SIGINT); }

}  // namespace millsim
