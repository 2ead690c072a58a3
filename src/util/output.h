// Output files: every file is written under a temporary name and renamed when complete, so an
// interrupted run never leaves a half file that looks whole.
#pragma once

#include <fstream>
#include <string>

namespace millsim {

/// A file being written; it appears under its final name only on commit().
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  AtomicFile(AtomicFile&&) = default;
  AtomicFile& operator=(AtomicFile&&) = default;
  ~AtomicFile();  ///< removes the temporary file if not committed

  std::ofstream& stream() { return out_; }
  template <class T>
  AtomicFile& operator<<(const T& v) {
    out_ << v;
    return *this;
  }
  /// Flushes, closes and renames to the final path. Throws RunError on an I/O failure.
  void commit();
  const std::string& path() const { return path_; }
  /// Everything written so far (the stream is flushed first), for checkpoints. Throws RunError on an I/O failure.
  std::string text_so_far();

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Creates the directory (and parents); throws InputError naming the option when it cannot.
void make_output_dir(const std::string& dir, const std::string& option = "--out");

/// Writes a whole file atomically.
void write_file_atomic(const std::string& path, const std::string& content);

/// Joins a directory and a file name.
std::string join_path(const std::string& dir, const std::string& name);

}  // namespace millsim
