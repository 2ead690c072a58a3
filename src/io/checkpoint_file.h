// Checkpoint files (DIR/checkpoint.msc): the full state of a run part-way, from which `millsim run
// --resume DIR` continues it to its end as if it had never stopped.
// Layout (little-endian): the line "MILLSIM-CHECKPOINT 1\n"; uint64 n and n bytes of a JSON header (what
// was run: the resolved scene, engine, seed, step, simulated time, wall time so far, why it was written);
// uint64 m and m bytes of state records (util/state_archive.h: the engine's, then each observer's);
// uint64 FNV-1a of all the bytes before it, so a damaged or cut file is refused.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace millsim {

struct Checkpoint {
  nlohmann::json header;
  std::string state;  ///< the records
};

/// Writes the file atomically (a run stopped while writing keeps its previous checkpoint).
void write_checkpoint(const std::string& path, const Checkpoint& c);
/// Reads and checks a checkpoint; throws InputError naming the file on a missing, foreign, damaged or
/// truncated file.
Checkpoint read_checkpoint(const std::string& path);

/// The file name of a run's checkpoint in its output directory.
inline constexpr const char* kCheckpointName = "checkpoint.msc";

}  // namespace millsim
