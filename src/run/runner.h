// Runner: one simulation from a scene to its outputs. Builds the charge and the engine, creates the
// observers the scene asks for, steps through settling and rotation, and writes summary.json and
// manifest.json. Ctrl-C (SIGINT) or SIGTERM ends the run cleanly with what was measured marked as partial.
//
// Checkpoints: a run with an output directory writes DIR/checkpoint.msc (io/checkpoint_file.h: the
// engine's state and every observer's) when it is interrupted or stopped (RunOptions::stop_at_s), and with
// outputs.checkpoint_every_s > 0 also at that interval and at the end of settling. A run resumed from it
// (RunOptions::resume) ends with the outputs of one uninterrupted run; with the DEM engine bit for bit.
// A run that reaches its end removes its checkpoint.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>
#include "observe/measurements.h"

#include "charge/charge.h"
#include "observe/observer.h"
#include "scene/scene.h"

namespace millsim {

struct RunOptions {
  std::string out_dir;       ///< where the files go; "" = no files (summary only, for tests)
  bool progress = false;     ///< draw a progress line on stderr
  std::string command_line;  ///< recorded in manifest.json
  /// Observers added to the ones the scene asks for (tests use this to look at frames).
  std::vector<Observer*> extra_observers;
  /// Builds the engine instead of make_engine (millsim analyse replays a LIGGGHTS run this way).
  std::function<std::unique_ptr<Engine>(const Scene&, const Charge&)> engine_factory;
  /// A checkpoint to continue from (the path of a checkpoint.msc written for this scene); "" = start.
  std::string resume;
  /// Stop once simulated time reaches this, as an interrupt would, writing a checkpoint. s (NaN: never)
  double stop_at_s = std::numeric_limits<double>::quiet_NaN();
};

struct RunOutcome {
  Measurements summary;      ///< what summary.json holds
  bool partial = false;      ///< the run did not reach its end (interrupted or stopped)
  bool interrupted = false;  ///< stopped by SIGINT or SIGTERM
  bool failed = false;       ///< stopped by a health check
  std::string failure;       ///< the health check's message
  std::string state_hash;    ///< FNV-1a of the final positions and velocities
  bool stopped = false;      ///< stopped at RunOptions::stop_at_s
  std::string checkpoint;    ///< the checkpoint the run left ("" = none: it finished, or could not write one)
};

/// What a checkpoint says about its run (the header of io/checkpoint_file.h), for `millsim run --resume`.
struct CheckpointInfo {
  std::string scene_toml;  ///< the resolved scene
  std::string scene_path;  ///< where it was read from
  std::string scene_name;
  std::string engine;      ///< engine name
  double time_s = 0;       ///< simulated time at the checkpoint. s
  double duration_s = 0;   ///< the run's run.duration_s. s
};
/// Reads a checkpoint's header; throws InputError naming the file when it is not a usable checkpoint.
CheckpointInfo read_checkpoint_info(const std::string& path);

/// Runs a scene. Health failures (with run.on_health = "stop") end the run with outcome.failed set and
/// the files written as partial; input errors throw InputError before anything is written.
RunOutcome run_scene(const Scene& scene, const RunOptions& options);

/// Hash of the particle state of a frame (positions and velocities, bit for bit).
std::string state_hash(const Frame& f);

/// Installs a SIGINT and SIGTERM handler that asks running loops to stop; interrupt_requested() is true
/// once either was received, interrupt_signal() says which (0: none).
void install_interrupt_handler();
bool interrupt_requested();
int interrupt_signal();
/// 128 + the signal received: 130 for SIGINT (Ctrl-C), 143 for SIGTERM.
int interrupted_exit_status();

/// Refuses, before a run starts, what would make it endless: more than run.max_steps steps from t0 to
/// run.duration_s at the step dt (made by `dt_rule`), or an output interval set below dt. Throws InputError
/// naming the key and where it was set.
void check_run_bounds(const Scene& scene, double dt, double t0, const std::string& dt_rule);

}  // namespace millsim
