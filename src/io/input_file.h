// InputFile: the one rule for what a reader of millsim's own files accepts (checkpoints, frames, summaries,
// manifests, calibrations, LIGGGHTS case manifests): a regular file (a symbolic link to one is followed;
// not a directory, FIFO, socket or device, so a reader never blocks on a pipe or reads /dev/zero forever),
// not a temporary file another writer is still filling (NAME.tmp.<pid>, util/output.h), and at most a
// stated number of bytes. Every refusal is an InputError "PATH: what it is; allowed: ...".
#pragma once

#include <cstdint>
#include <string>

namespace millsim {

/// Upper bounds of the files millsim reads back. bytes
inline constexpr std::uint64_t kMaxJsonFileBytes = std::uint64_t(256) << 20;     ///< summary, manifest, calibration
inline constexpr std::uint64_t kMaxBinaryFileBytes = std::uint64_t(64) << 30;    ///< checkpoints and frames

/// Checks `path` against the rule and returns its size in bytes. `allowed` completes the message.
std::uint64_t check_input_file(const std::string& path, std::uint64_t max_bytes, const std::string& allowed);

/// The whole file, read after check_input_file through a descriptor opened without blocking and checked
/// again (fstat), so a file swapped for a FIFO in between is refused too.
std::string read_input_file(const std::string& path, std::uint64_t max_bytes, const std::string& allowed);

}  // namespace millsim
