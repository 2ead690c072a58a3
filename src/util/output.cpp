#include "util/output.h"

#include <fstream>
#include <iterator>

#include <unistd.h>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "util/error.h"

namespace fs = std::filesystem;

namespace millsim {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp." + std::to_string(::getpid())), out_(tmp_, std::ios::binary) {
  if (!out_) throw RunError("cannot write '" + tmp_ + "': " + std::strerror(errno));
  out_.precision(10);
}

std::string AtomicFile::text_so_far() {
  out_.flush();
  std::ifstream in(tmp_, std::ios::binary);
  if (!out_ || !in) throw RunError("cannot read back '" + tmp_ + "' for a checkpoint: " + std::strerror(errno));
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    fs::remove(tmp_, ec);
  }
}

void AtomicFile::commit() {
  if (committed_) return;
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) throw RunError("writing '" + path_ + "' failed");
  std::error_code ec;
  fs::rename(tmp_, path_, ec);
  if (ec) throw RunError("cannot rename '" + tmp_ + "' to '" + path_ + "': " + ec.message());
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
