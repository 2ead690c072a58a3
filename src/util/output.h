// Output files: every file is written under a temporary name (NAME.millsim.tmp.<pid>) and renamed when
// complete, so an interrupted run never leaves a half file that looks whole. The temporary files a process
// has open are removed by that process on every exit path it has (commit, destruction while unwinding,
// std::exit); what a kill -9 leaves is swept by the next run into the folder (sweep_stale_temporaries).
// Readers refuse every NAME.tmp.<pid> (any writer's); the sweep removes only millsim's own form, so an
// --out shared with other programs (/tmp) keeps their temporaries.
#pragma once

#include <fstream>
#include <string>
#include <sys/types.h>

#include "util/error.h"

namespace millsim {

/// A file being written; it appears under its final name only on commit().
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  AtomicFile(AtomicFile&&) noexcept;
  AtomicFile& operator=(AtomicFile&&) noexcept;
  ~AtomicFile();  ///< removes the temporary file if not committed

  std::ofstream& stream() { return out_; }
  template <class T>
  AtomicFile& operator<<(const T& v) {
    out_ << v;
    return *this;
  }
  /// Flushes, closes and renames to the final path. Throws OutputError with the reason on an I/O failure.
  void commit();
  const std::string& path() const { return path_; }
  /// Everything written so far (the stream is flushed first), for checkpoints. Throws OutputError on an I/O failure.
  std::string text_so_far();

 private:
  void discard();
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// The temporary name of `path` for this process: path.millsim.tmp.<pid>.
std::string temporary_name(const std::string& path);
/// The pid of a temporary file name (NAME.tmp.<digits>, NAME not empty: any writer's), 0 for any other name.
pid_t temporary_file_pid(const std::string& file_name);
/// The pid of a temporary name of millsim's own form (NAME.millsim.tmp.<digits>), 0 for any other name.
pid_t millsim_temporary_pid(const std::string& file_name);
/// A temporary file this process is writing, removed at std::exit if still there (unregister when done).
void register_temporary(const std::string& tmp_path);
void unregister_temporary(const std::string& tmp_path);
/// Removes every temporary file millsim's dead processes left in `dir` and its direct subfolders (frames/):
/// only names NAME.millsim.tmp.<pid> whose pid is not alive. Returns how many were removed.
int sweep_stale_temporaries(const std::string& dir);

/// Creates the directory (and parents); throws InputError naming the option when it cannot.
void make_output_dir(const std::string& dir, const std::string& option = "--out");

/// Writes a whole file atomically.
void write_file_atomic(const std::string& path, const std::string& content);

/// Joins a directory and a file name.
std::string join_path(const std::string& dir, const std::string& name);

}  // namespace millsim
