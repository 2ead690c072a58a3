// InputFile: the one rule for what a reader of millsim's own files accepts (checkpoints, frames, summaries,
// manifests, calibrations, run tables such as flights.csv, LIGGGHTS case files, dumps and logs): a regular file (a symbolic link to one is followed;
// not a directory, FIFO, socket or device, so a reader never blocks on a pipe or reads /dev/zero forever),
// not a temporary file another writer is still filling (NAME.tmp.<pid>, util/output.h), and at most a
// stated number of bytes. Every refusal is an InputError "PATH: what it is; allowed: ...".
#pragma once

#include <cstdint>
#include <fstream>
#include <string>

namespace millsim {

/// Upper bounds of the files millsim reads back. bytes
inline constexpr std::uint64_t kMaxJsonFileBytes = std::uint64_t(64) << 20;      ///< summary, manifest, calibration (a summary is ~20 kB)
inline constexpr std::uint64_t kMaxBinaryFileBytes = std::uint64_t(64) << 30;    ///< checkpoints and frames
inline constexpr std::uint64_t kMaxTableFileBytes = std::uint64_t(16) << 30;     ///< CSV tables, LIGGGHTS dumps, logs, torque files

/// Checks `path` against the rule and returns its size in bytes. `allowed` completes the message.
std::uint64_t check_input_file(const std::string& path, std::uint64_t max_bytes, const std::string& allowed);

/// The whole file, read after check_input_file through a descriptor opened without blocking and checked
/// again (fstat), so a file swapped for a FIFO in between is refused too.
std::string read_input_file(const std::string& path, std::uint64_t max_bytes, const std::string& allowed);

/// A stream on `path` for a reader that goes line by line (tables, dumps, logs), after check_input_file;
/// an InputError when the open fails. The check and the open are two calls: a FIFO swapped in between
/// would block the open (read_input_file closes that gap for files read whole).
std::ifstream open_input_file(const std::string& path, std::uint64_t max_bytes, const std::string& allowed);

/// Whether `path` is a file a reader may take (the rule above, any size): the test of "is the file there"
/// that never opens it, so a FIFO or a writer's temporary in its place counts as absent, not as a block.
bool is_input_file(const std::string& path);

}  // namespace millsim
