// RunCheckpoint: what a run writes into, and checks of, the header of its checkpoint (io/checkpoint_file.h):
// the resolved scene, engine and observer count it was written for, the simulated and wall time so far, when
// the run started and was resumed, and why the checkpoint was written.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "io/checkpoint_file.h"
#include "scene/scene.h"

namespace millsim {

/// What a checkpoint's header says about its run, every field read with its type checked.
struct CheckpointInfo {
  std::string scene_toml;   ///< the resolved scene
  std::string scene_path;   ///< where it was read from
  std::string scene_name;
  std::string engine;       ///< engine name
  int observers = 0;        ///< how many observers saved their state after the engine's
  std::int64_t step = 0;    ///< steps taken
  double time_s = 0;        ///< simulated time at the checkpoint. s
  double duration_s = 0;    ///< the run's run.duration_s. s
  double wall_s = 0;        ///< wall time of the run so far. s
  std::string started_utc;  ///< when the run first started
  nlohmann::json resumed = nlohmann::json::array();  ///< the times it was resumed (objects)
};
/// The header of a read checkpoint (io/checkpoint_file.h), typed. Throws InputError "PATH: header: KEY: what
/// is wrong; allowed: ..." for a missing field or one of the wrong type or range.
CheckpointInfo checkpoint_info(const Checkpoint& c, const std::string& path);
/// Reads a checkpoint and its header; throws InputError naming the file (and the field) when it is not a
/// usable checkpoint.
CheckpointInfo read_checkpoint_info(const std::string& path);

/// Why a checkpoint is written (its header's "reason").
inline constexpr const char* kCheckpointInterval = "interval";
inline constexpr const char* kCheckpointSettled = "end of settling";
inline constexpr const char* kCheckpointInterrupted = "interrupted";
inline constexpr const char* kCheckpointStopped = "stop_at_s";

/// The run a checkpoint's header describes, besides its scene.
struct CheckpointRun {
  std::string engine;            ///< EngineInfo::name
  int observers = 0;             ///< how many observers saved their state after the engine's
  std::int64_t step = 0;         ///< steps taken
  double time_s = 0;             ///< simulated time. s
  double wall_s = 0;             ///< wall time of the run so far, earlier invocations included. s
  std::string started_utc;       ///< when the run first started
  nlohmann::json resumed;        ///< the times it was resumed (an array)
  std::string not_carried;       ///< Engine::restore_caveat
};
/// The header of a checkpoint of `run` of `scene`, written for `reason`.
nlohmann::json checkpoint_header(const Scene& scene, const CheckpointRun& run, const char* reason);

/// Refuses (InputError naming `path`) a checkpoint written for another resolved scene, engine or number of
/// observers than this run's.
void check_checkpoint_fits(const CheckpointInfo& c, const std::string& path, const Scene& scene, const std::string& engine, int observers);

/// The current UTC time, ISO 8601 (2026-12-23T21:44:07Z).
std::string utc_now();

}  // namespace millsim
