#include "util/process_launcher.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <csignal>
#include <cstring>
#include <mutex>

#include "util/error.h"

extern char** environ;

namespace millsim {
namespace {

/// SIGINT and SIGQUIT ignored while any shielded child runs (counted across threads, as glibc's system).
class InterruptShield {
 public:
  explicit InterruptShield(bool on) : on_(on) {
    if (!on_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (depth_++ > 0) return;
    struct sigaction ign {};
    ign.sa_handler = SIG_IGN;
    sigemptyset(&ign.sa_mask);
    sigaction(SIGINT, &ign, &saved_int_);
    sigaction(SIGQUIT, &ign, &saved_quit_);
  }
  ~InterruptShield() {
    if (!on_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (--depth_ > 0) return;
    sigaction(SIGINT, &saved_int_, nullptr);
    sigaction(SIGQUIT, &saved_quit_, nullptr);
  }
  InterruptShield(const InterruptShield&) = delete;
  InterruptShield& operator=(const InterruptShield&) = delete;

 private:
  bool on_;
  static std::mutex mutex_;
  static int depth_;
  static struct sigaction saved_int_, saved_quit_;
};
std::mutex InterruptShield::mutex_;
int InterruptShield::depth_ = 0;
struct sigaction InterruptShield::saved_int_, InterruptShield::saved_quit_;

/// posix_spawn's attributes and file actions, released on every path.
struct SpawnSetup {
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attr;
  SpawnSetup() {
    posix_spawn_file_actions_init(&actions);
    posix_spawnattr_init(&attr);
    // The child starts with SIGINT and SIGQUIT at their defaults, whatever the shield did here.
    sigset_t def;
    sigemptyset(&def);
    sigaddset(&def, SIGINT);
    sigaddset(&def, SIGQUIT);
    posix_spawnattr_setsigdefault(&attr, &def);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
  }
  ~SpawnSetup() {
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
  }
};

}  // namespace

bool ProcessResult::interrupted() const {
  return exit_status == kExitInterrupted || exit_status == kExitTerminated || term_signal == SIGINT || term_signal == SIGTERM;
}

std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string d; std::getline(dirs, d, ':');) {
    const std::filesystem::path p = std::filesystem::path(d.empty() ? "." : d) / program;
    std::error_code ec;
    if (std::filesystem::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

std::string self_executable() {
  char exe[4096] = {0};
  if (readlink("/proc/self/exe", exe, sizeof exe - 1) <= 0) throw RunError("cannot find the millsim executable (/proc/self/exe)");
  return exe;
}

ProcessResult launch_process(const ProcessSpec& spec) {
  if (spec.argv.empty()) throw RunError("launch_process: no program given");
  std::vector<char*> argv, envp;
  for (const auto& a : spec.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (char** e = environ; *e; ++e) envp.push_back(*e);
  for (const auto& e : spec.env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);

  SpawnSetup setup;
  int pipe_fd[2] = {-1, -1};
  // Into the working directory first, so that a relative log path is taken from it.
  if (!spec.cwd.empty()) posix_spawn_file_actions_addchdir_np(&setup.actions, spec.cwd.c_str());
  if (!spec.log_path.empty()) {
    posix_spawn_file_actions_addopen(&setup.actions, 1, spec.log_path.c_str(), O_WRONLY | O_CREAT | (spec.append_log ? O_APPEND : O_TRUNC), 0644);
    posix_spawn_file_actions_adddup2(&setup.actions, 1, 2);
  } else if (spec.capture) {
    if (pipe(pipe_fd) != 0) throw RunError("launch_process: cannot create a pipe: " + std::string(std::strerror(errno)));
    posix_spawn_file_actions_adddup2(&setup.actions, pipe_fd[1], 1);
    posix_spawn_file_actions_addclose(&setup.actions, pipe_fd[0]);
    posix_spawn_file_actions_addclose(&setup.actions, pipe_fd[1]);
  }
  InterruptShield shield(spec.shield_interrupts);
  pid_t pid = -1;
  const int err = posix_spawnp(&pid, argv[0], &setup.actions, &setup.attr, argv.data(), envp.data());
  if (pipe_fd[1] >= 0) close(pipe_fd[1]);
  if (err != 0) {
    if (pipe_fd[0] >= 0) close(pipe_fd[0]);
    throw RunError("cannot start " + spec.argv[0] + ": " + std::strerror(err));
  }
  ProcessResult out;
  if (pipe_fd[0] >= 0) {
    char buf[4096];
    for (ssize_t n; (n = read(pipe_fd[0], buf, sizeof buf)) != 0;)
      if (n > 0) out.output.append(buf, size_t(n));
      else if (errno != EINTR) break;
    close(pipe_fd[0]);
  }
  int st = 0;
  while (waitpid(pid, &st, 0) < 0)
    if (errno != EINTR) throw RunError("waiting for " + spec.argv[0] + ": " + std::strerror(errno));
  out.exit_status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  out.term_signal = WIFSIGNALED(st) ? WTERMSIG(st) : 0;
  return out;
}

}  // namespace millsim
