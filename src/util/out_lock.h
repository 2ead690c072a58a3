// OutDirLock: one writer per output folder. A run takes an exclusive lock (flock) on DIR/.millsim.lock for as
// long as it writes into DIR; a second millsim that tries the same folder is refused at once (InputError,
// exit 2) with the folder and the pid of the holder. The lock dies with its process (kill -9 included), so
// a stale lock file never blocks; the holder removes the file when it lets go. Within one process the lock
// is re-entrant (a command and the run it makes into the same folder). Taking the lock first sweeps the
// folder's temporary files of dead processes (util/output.h).
#pragma once

#include <string>

namespace millsim {

class OutDirLock {
 public:
  /// Locks `dir` (which must exist). Throws InputError when another process holds it.
  explicit OutDirLock(const std::string& dir);
  OutDirLock(const OutDirLock&) = delete;
  OutDirLock& operator=(const OutDirLock&) = delete;
  ~OutDirLock();

 private:
  std::string key_;  ///< the folder's canonical path
};

/// The lock file's name in a folder.
inline constexpr const char* kOutLockName = ".millsim.lock";

}  // namespace millsim
