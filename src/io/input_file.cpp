#include "io/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "util/error.h"
#include "util/output.h"

namespace millsim {
namespace {

/// What a non-regular file is, for the message.
std::string kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISFIFO(m)) return "a FIFO (named pipe)";
  if (S_ISSOCK(m)) return "a socket";
  if (S_ISCHR(m) || S_ISBLK(m)) return "a device";
  return "not a regular file";
}

/// Refuses what `st` says is not a regular file of at most max_bytes.
void check_stat(const std::string& path, const struct stat& st, std::uint64_t max_bytes, const std::string& allowed) {
  if (!S_ISREG(st.st_mode)) throw InputError(path + ": is " + kind_of(st.st_mode) + ", not a regular file; allowed: " + allowed);
  if (std::uint64_t(st.st_size) > max_bytes)
    throw InputError(path + ": is " + std::to_string(st.st_size) + " bytes; allowed: " + allowed + ", of at most " + std::to_string(max_bytes) + " bytes");
}

/// Closes a descriptor on every exit path.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::uint64_t check_input_file(const std::string& path, std::uint64_t max_bytes, const std::string& allowed) {
  if (temporary_file_pid(std::filesystem::path(path).filename().string()) > 0)
    throw InputError(path + ": is a temporary file (NAME.tmp.<pid>: a writer has not finished it or was killed); allowed: " + allowed);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path + ": cannot be read (" + std::strerror(errno) + "); allowed: " + allowed);
  check_stat(path, st, max_bytes, allowed);
  return std::uint64_t(st.st_size);
}

std::string read_input_file(const std::string& path, std::uint64_t max_bytes, const std::string& allowed) {
  check_input_file(path, max_bytes, allowed);
  // O_NONBLOCK: opening a FIFO put in place after the check returns at once; fstat then refuses it.
  Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (f.fd < 0) throw InputError(path + ": cannot be read (" + std::strerror(errno) + "); allowed: " + allowed);
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) throw InputError(path + ": cannot be read (" + std::strerror(errno) + "); allowed: " + allowed);
  check_stat(path, st, max_bytes, allowed);
  std::string out;
  out.reserve(std::size_t(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(f.fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path + ": reading failed (" + std::strerror(errno) + "); allowed: " + allowed);
    if (n == 0) break;
    if (out.size() + std::size_t(n) > max_bytes) throw InputError(path + ": grew past " + std::to_string(max_bytes) + " bytes while read; allowed: " + allowed);
    out.append(buf, std::size_t(n));
  }
  return out;
}

std::ifstream open_input_file(const std::string& path, std::uint64_t max_bytes, const std::string& allowed) {
  check_input_file(path, max_bytes, allowed);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot be read (" + std::strerror(errno) + "); allowed: " + allowed);
  return in;
}

bool is_input_file(const std::string& path) {
  if (temporary_file_pid(std::filesystem::path(path).filename().string()) > 0) return false;
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

}  // namespace millsim
