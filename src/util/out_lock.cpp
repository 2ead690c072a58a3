#include "util/out_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>

#include "util/error.h"
#include "util/output.h"

namespace fs = std::filesystem;

namespace millsim {
namespace {

/// The folders this process holds: the lock file's descriptor and how many holders share it.
struct Held {
  int fd = -1;
  int count = 0;
  std::string file;
};
std::mutex g_mutex;
std::map<std::string, Held>& held() {
  static std::map<std::string, Held> m;
  return m;
}

/// The pid written into a lock file ("unknown" when it cannot be read).
std::string holder_of(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string s = n > 0 ? std::string(buf, size_t(n)) : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s.empty() ? "unknown" : s;
}

/// Opens and locks the lock file; retries when the holder removed the file between our open and lock.
int lock_file(const std::string& dir, const std::string& file) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw InputError("--out: cannot create the lock file '" + file + "': " + std::strerror(errno) + "; allowed: a folder this user can write");
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      const std::string pid = holder_of(fd);
      ::close(fd);
      if (e == EWOULDBLOCK)
        throw InputError(dir + ": another millsim (pid " + pid + ") is writing into this folder; allowed: one run per --out folder at a time (wait for it, or choose another --out)");
      throw InputError("--out: cannot lock '" + file + "': " + std::strerror(e));
    }
    // The file we locked must still be the one at the path (the last holder unlinks it on leaving).
    struct stat a {}, b {};
    if (::fstat(fd, &a) == 0 && ::stat(file.c_str(), &b) == 0 && a.st_ino == b.st_ino && a.st_dev == b.st_dev) {
      const std::string pid = std::to_string(::getpid()) + "\n";
      if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
        // The pid is for messages only; a folder without room for it still locks.
      }
      return fd;
    }
    ::close(fd);
  }
  throw InputError("--out: cannot lock '" + file + "': it keeps being replaced");
}

}  // namespace

OutDirLock::OutDirLock(const std::string& dir) {
  std::error_code ec;
  key_ = fs::weakly_canonical(fs::absolute(dir), ec).string();
  if (ec) key_ = dir;
  std::lock_guard<std::mutex> lock(g_mutex);
  Held& h = held()[key_];
  if (h.count == 0) {
    h.file = join_path(key_, kOutLockName);
    try {
      h.fd = lock_file(dir, h.file);
    } catch (...) {
      held().erase(key_);
      throw;
    }
    sweep_stale_temporaries(key_);
  }
  ++h.count;
}

OutDirLock::~OutDirLock() {
  std::lock_guard<std::mutex> lock(g_mutex);
  auto it = held().find(key_);
  if (it == held().end() || --it->second.count > 0) return;
  // Unlink while still holding the lock, so no one locks a file about to go.
  ::unlink(it->second.file.c_str());
  ::close(it->second.fd);
  held().erase(it);
}

}  // namespace millsim
