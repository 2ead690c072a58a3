#include "util/child_group.h"

#include <signal.h>
#include <sys/wait.h>

#include <atomic>
#include <cerrno>

#include "run/interrupt.h"

namespace millsim {
namespace {

std::mutex g_mutex;
std::atomic<pid_t> g_group{0};  ///< the group's id (0: no child runs)
int g_members = 0;              ///< children started and not yet reaped

}  // namespace

void forward_to_children(int sig) {
  const pid_t g = g_group.load();
  if (g > 0) kill(-g, sig);
}

ChildStart::ChildStart() : lock_(g_mutex) {
  if (g_members == 0) begin_child_signals();
}

ChildStart::~ChildStart() {
  if (!joined_ && g_members == 0) end_child_signals();
}

pid_t ChildStart::group() const { return g_members > 0 ? g_group.load() : 0; }

void ChildStart::joined(pid_t pid) {
  if (g_members++ == 0) g_group.store(pid);
  joined_ = true;
}

int reap_child(pid_t pid) {
  // It ends; it stays a zombie, and so a member of the group, until it is reaped below under the lock.
  siginfo_t info{};
  while (waitid(P_PID, id_t(pid), &info, WEXITED | WNOWAIT) < 0 && errno == EINTR) {
  }
  int status = 0;
  bool last = false;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    last = --g_members == 0;
    if (last) g_group.store(0);
    // The signal actions are restored (or a deferred signal taken) under the lock, before another child
    // can begin them again.
    if (last) end_child_signals();
  }
  return status;
}

}  // namespace millsim
