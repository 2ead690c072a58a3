#include "util/process_launcher.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>

#include "run/interrupt.h"
#include "util/child_group.h"
#include "util/error.h"

extern char** environ;

namespace millsim {
namespace {

/// A file descriptor closed on every path.
struct Fd {
  int fd = -1;
  Fd() = default;
  explicit Fd(int f) : fd(f) {}
  ~Fd() { close_now(); }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  void close_now() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

/// Everything the child needs, made before fork: between fork and exec the child may only make
/// async-signal-safe calls (this process has other threads).
struct ChildPlan {
  std::string program;  ///< the file to exec (looked up on PATH here when argv[0] holds no '/')
  std::vector<char*> argv, envp;
  const char* cwd = nullptr;
  int in = -1, out = -1, err = -1;  ///< descriptors that become the child's 0, 1 and 2 (-1: this process's)
  int status_fd = -1;               ///< the write end of the pipe the child reports a failed exec on
  pid_t group = 0;                  ///< the group to join (0: lead a new one)
  pid_t parent = 0;
  sigset_t mask;  ///< the signal mask the program starts with (this thread's before fork blocked all)
};

[[noreturn]] void child_fail(int fd) {
  const int e = errno;
  ssize_t ignored = write(fd, &e, sizeof e);
  (void)ignored;
  _exit(127);
}

/// In the child, after fork: join the group, die with the parent, take the descriptors, exec.
[[noreturn]] void exec_child(const ChildPlan& p) {
  setpgid(0, p.group);
  // Told to stop (SIGTERM: a millsim run then writes its checkpoint) when the thread that started it ends,
  // whichever way this process ends (exit, abort, SIGKILL). A parent gone already: stop now.
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != p.parent) _exit(128 + SIGTERM);
  // Caught signals to their default before they are unblocked (exec would do it, but a signal between
  // here and exec would run this process's handler in the child); ignored ones stay ignored (nohup).
  for (int sig = 1; sig < NSIG; ++sig) {
    struct sigaction old {};
    if (sig == SIGKILL || sig == SIGSTOP || sigaction(sig, nullptr, &old) != 0) continue;
    if ((old.sa_flags & SA_SIGINFO) || (old.sa_handler != SIG_DFL && old.sa_handler != SIG_IGN)) {
      struct sigaction dfl {};
      dfl.sa_handler = SIG_DFL;
      sigemptyset(&dfl.sa_mask);
      sigaction(sig, &dfl, nullptr);
    }
  }
  if (p.cwd && chdir(p.cwd) != 0) child_fail(p.status_fd);
  if (p.in >= 0 && dup2(p.in, 0) < 0) child_fail(p.status_fd);
  if (p.out >= 0 && dup2(p.out, 1) < 0) child_fail(p.status_fd);
  if (p.err >= 0 && dup2(p.err, 2) < 0) child_fail(p.status_fd);
  sigprocmask(SIG_SETMASK, &p.mask, nullptr);
  execve(p.program.c_str(), p.argv.data(), p.envp.data());
  child_fail(p.status_fd);
}

/// A started child: reaped on every path (an exception while it runs tells it to stop first).
class Child {
 public:
  explicit Child(pid_t pid) : pid_(pid) {}
  ~Child() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    reap_child(pid_);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  int wait() {
    const int st = reap_child(pid_);
    pid_ = -1;
    return st;
  }

 private:
  pid_t pid_;
};

/// The file to exec for argv[0]: as given when it holds a '/' (from the child's working directory, as a
/// shell would), else the first match on PATH ("" when none).
std::string program_path(const std::string& name) { return name.find('/') != std::string::npos ? name : find_on_path(name); }

int open_log(const ProcessSpec& spec) {
  const std::filesystem::path log = spec.cwd.empty() || std::filesystem::path(spec.log_path).is_absolute()
                                        ? std::filesystem::path(spec.log_path)
                                        : std::filesystem::path(spec.cwd) / spec.log_path;
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (spec.append_log ? O_APPEND : O_TRUNC), 0644);
  if (fd < 0) throw RunError("cannot start " + spec.argv[0] + ": cannot open its log " + log.string() + ": " + std::strerror(errno));
  return fd;
}

}  // namespace

bool ProcessResult::interrupted() const {
  return exit_status == kExitInterrupted || exit_status == kExitTerminated || exit_status == 128 + SIGHUP || term_signal == SIGINT ||
         term_signal == SIGTERM || term_signal == SIGHUP;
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

std::string log_tail(const std::string& path, size_t max_chars, bool one_line) {
  std::ifstream f(path, std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  while (!all.empty() && (all.back() == '\n' || all.back() == '\r' || all.back() == ' ')) all.pop_back();
  if (all.size() > max_chars) all = "..." + all.substr(all.size() - max_chars);
  if (one_line)
    for (char& c : all)
      if (c == '\n' || c == '\r') c = ' ';
  return all;
}

std::string self_executable() {
  char exe[4096] = {0};
  if (readlink("/proc/self/exe", exe, sizeof exe - 1) <= 0) throw RunError("cannot find the millsim executable (/proc/self/exe)");
  return exe;
}

ProcessResult launch_process(const ProcessSpec& spec) {
  if (spec.argv.empty()) throw RunError("launch_process: no program given");
  ProcessResult out;
  // A sweep's run is not started once this process has been asked to stop: it is as if the signal had
  // stopped it (a run has nothing to lose then). A figure or a tool still runs (an interrupted run draws its
  // partial figures).
  if (spec.not_after_stop && interrupt_requested()) {
    out.term_signal = interrupt_signal();
    return out;
  }
  ChildPlan p;
  p.program = program_path(spec.argv[0]);
  if (p.program.empty()) throw RunError("cannot start " + spec.argv[0] + ": not found on PATH");
  for (const auto& a : spec.argv) p.argv.push_back(const_cast<char*>(a.c_str()));
  p.argv.push_back(nullptr);
  for (char** e = environ; *e; ++e) p.envp.push_back(*e);
  for (const auto& e : spec.env) p.envp.push_back(const_cast<char*>(e.c_str()));
  p.envp.push_back(nullptr);
  if (!spec.cwd.empty()) p.cwd = spec.cwd.c_str();

  // Standard input from /dev/null: a child in a group of its own must not read the terminal (it would be
  // stopped), and none of millsim's children reads its input.
  Fd in(::open("/dev/null", O_RDONLY | O_CLOEXEC)), log, pipe_r, pipe_w, status_r, status_w;
  p.in = in.fd;
  if (!spec.log_path.empty()) {
    log.fd = open_log(spec);
    p.out = p.err = log.fd;
  } else if (spec.capture) {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw RunError("launch_process: cannot create a pipe: " + std::string(std::strerror(errno)));
    pipe_r.fd = fds[0];
    pipe_w.fd = fds[1];
    p.out = pipe_w.fd;
  }
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw RunError("launch_process: cannot create a pipe: " + std::string(std::strerror(errno)));
  status_r.fd = fds[0];
  status_w.fd = p.status_fd = fds[1];
  p.parent = getpid();

  std::unique_ptr<Child> child;
  {
    ChildStart start;
    p.group = start.group();
    sigset_t all;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &p.mask);
    const int before = interrupt_signal();
    const pid_t pid = fork();
    if (pid == 0) exec_child(p);
    const int fork_errno = errno;
    if (pid > 0) {
      setpgid(pid, p.group ? p.group : pid);  // as the child does itself (whichever runs first)
      start.joined(pid);
      child = std::make_unique<Child>(pid);
    }
    pthread_sigmask(SIG_SETMASK, &p.mask, nullptr);
    if (pid < 0) throw RunError("cannot start " + spec.argv[0] + ": " + std::strerror(fork_errno));
    // A signal that came between fork and joining found no group to pass it on to: it goes to this child.
    const int now = interrupt_signal();
    if (now && !before) kill(pid, now);
  }
  status_w.close_now();
  pipe_w.close_now();
  int exec_errno = 0;
  for (ssize_t n; (n = read(status_r.fd, &exec_errno, sizeof exec_errno)) < 0 && errno == EINTR;) {
  }
  if (exec_errno != 0) {
    child->wait();
    throw RunError("cannot start " + spec.argv[0] + ": " + std::strerror(exec_errno));
  }
  if (pipe_r.fd >= 0) {
    char buf[4096];
    for (ssize_t n; (n = read(pipe_r.fd, buf, sizeof buf)) != 0;)
      if (n > 0) out.output.append(buf, size_t(n));
      else if (errno != EINTR) break;
  }
  const int st = child->wait();
  out.exit_status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  out.term_signal = WIFSIGNALED(st) ? WTERMSIG(st) : 0;
  return out;
}

}  // namespace millsim
