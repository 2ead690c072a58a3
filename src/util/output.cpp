#include "util/output.h"

#include <fstream>
#include <iterator>
#include <mutex>
#include <set>
#include <vector>

#include <signal.h>
#include <unistd.h>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string_view>

#include "util/error.h"

namespace fs = std::filesystem;

namespace millsim {
namespace {

/// The temporary files this process has open, removed at std::exit (a path that does not unwind).
struct Temporaries {
  std::mutex m;
  std::set<std::string> paths;
};
Temporaries& temporaries() {
  static Temporaries* t = [] {
    auto* p = new Temporaries;  // never destroyed: used by the atexit handler after static destructors may have run
    std::atexit([] {
      std::lock_guard<std::mutex> lock(temporaries().m);
      for (const auto& f : temporaries().paths) ::unlink(f.c_str());
      temporaries().paths.clear();
    });
    return p;
  }();
  return *t;
}

/// The reason of the last failed system call, for messages ("No space left on device").
std::string reason(int err) { return err ? std::strerror(err) : "an I/O error"; }

/// A name's pid when it is alive; false for a dead one (ESRCH). EPERM: alive, another user's.
bool alive(pid_t pid) { return ::kill(pid, 0) == 0 || errno != ESRCH; }

}  // namespace

std::string temporary_name(const std::string& path) { return path + ".millsim.tmp." + std::to_string(::getpid()); }

pid_t temporary_file_pid(const std::string& name) {
  const size_t at = name.rfind(".tmp.");
  if (at == std::string::npos || at == 0 || at + 5 >= name.size() || name.size() - at - 5 > 9) return 0;
  pid_t pid = 0;
  for (size_t i = at + 5; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9') return 0;
    pid = pid * 10 + (name[i] - '0');
  }
  return pid;
}

pid_t millsim_temporary_pid(const std::string& name) {
  const pid_t pid = temporary_file_pid(name);
  static constexpr std::string_view kMark = ".millsim";
  const size_t at = name.rfind(".tmp.");
  return pid > 0 && at > kMark.size() && std::string_view(name).substr(at - kMark.size(), kMark.size()) == kMark ? pid : 0;
}

void register_temporary(const std::string& tmp_path) {
  Temporaries& t = temporaries();
  std::lock_guard<std::mutex> lock(t.m);
  t.paths.insert(tmp_path);
}

void unregister_temporary(const std::string& tmp_path) {
  Temporaries& t = temporaries();
  std::lock_guard<std::mutex> lock(t.m);
  t.paths.erase(tmp_path);
}

int sweep_stale_temporaries(const std::string& dir) {
  int removed = 0;
  // The files of one folder; its subfolders into `subdirs`.
  const auto sweep = [&](const fs::path& d, std::vector<fs::path>* subdirs) {
    std::error_code ec;
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
      std::error_code e2;
      if (it->is_symlink(e2)) continue;
      if (it->is_directory(e2)) {
        if (subdirs) subdirs->push_back(it->path());
        continue;
      }
      const pid_t pid = millsim_temporary_pid(it->path().filename().string());
      if (pid > 0 && pid != ::getpid() && !alive(pid) && it->is_regular_file(e2) && fs::remove(it->path(), e2)) ++removed;
    }
  };
  std::vector<fs::path> subdirs;
  sweep(dir, &subdirs);
  for (const auto& d : subdirs) sweep(d, nullptr);
  return removed;
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_(temporary_name(path_)) {
  register_temporary(tmp_);
  out_.open(tmp_, std::ios::binary);
  if (!out_) {
    const int e = errno;
    unregister_temporary(tmp_);
    throw OutputError("cannot write '" + tmp_ + "': " + reason(e));
  }
  out_.precision(10);
}

AtomicFile::AtomicFile(AtomicFile&& o) noexcept : path_(std::move(o.path_)), tmp_(std::move(o.tmp_)), out_(std::move(o.out_)), committed_(o.committed_) {
  o.committed_ = true;  // the moved-from file owns no temporary
}

AtomicFile& AtomicFile::operator=(AtomicFile&& o) noexcept {
  if (this != &o) {
    discard();
    path_ = std::move(o.path_);
    tmp_ = std::move(o.tmp_);
    out_ = std::move(o.out_);
    committed_ = o.committed_;
    o.committed_ = true;
  }
  return *this;
}

std::string AtomicFile::text_so_far() {
  out_.flush();
  const int e = errno;
  std::ifstream in(tmp_, std::ios::binary);
  if (!out_ || !in) throw OutputError("cannot read back '" + tmp_ + "' for a checkpoint: " + reason(out_ ? errno : e));
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void AtomicFile::discard() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  fs::remove(tmp_, ec);
  unregister_temporary(tmp_);
  committed_ = true;
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::commit() {
  if (committed_) return;
  // errno of the write that failed: a failed stream makes no further system calls.
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  const int write_errno = errno;
  out_.close();
  const int close_errno = errno;
  if (!ok || out_.fail()) {
    const int e = !ok ? write_errno : close_errno;
    discard();
    throw OutputError("writing '" + path_ + "' failed: " + reason(e));
  }
  std::error_code ec;
  fs::rename(tmp_, path_, ec);
  if (ec) {
    discard();
    throw OutputError("cannot rename '" + tmp_ + "' to '" + path_ + "': " + ec.message());
  }
  unregister_temporary(tmp_);
  committed_ = true;
}

void make_output_dir(const std::string& dir, const std::string& option) {
  if (dir.empty()) throw InputError(option + ": no output directory given; allowed: a directory path");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec))
    throw InputError(option + ": cannot create directory '" + dir + "': " + (ec ? ec.message() : "not a directory") +
                     "; allowed: a directory path that can be created");
  // An existing directory millsim cannot write into is bad input too (not a failure halfway through a run).
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(option + ": cannot write into directory '" + dir + "': " + std::strerror(errno) + "; allowed: a directory this user can write");
}

void write_file_atomic(const std::string& path, const std::string& content) {
  AtomicFile f(path);
  f << content;
  f.commit();
}

std::string join_path(const std::string& dir, const std::string& name) { return (fs::path(dir) / name).string(); }

}  // namespace millsim
