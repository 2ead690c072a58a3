// RunPlan: the parts of one run, built and checked before any file is written: the charge, the engine, the
// drum geometry, the observers the scene asks for (in the order they see frames), whether the run can write
// checkpoints, and the checkpoint it continues from, read and matched to it. Nothing in it has acted yet: it
// is to the live run (run/live_run.h) what MuJoCo's mjModel is to its mjData.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "charge/charge.h"
#include "engine/drum_geometry.h"
#include "engine/engine.h"
#include "io/checkpoint_file.h"
#include "observe/flight_feed.h"
#include "observe/observer.h"
#include "run/run_checkpoint.h"
#include "run/run_options.h"
#include "scene/scene.h"

namespace millsim {

class RunPlan {
 public:
  /// Builds the charge, engine and observers of `scene` and checks the run: its bounds (check_run_bounds),
  /// the shell sensor's step, that checkpoints can be written when asked, and that options.resume fits. A
  /// resumed run's charge is built without run.bed: the checkpoint's state replaces it, and the bed may have gone.
  /// Throws InputError, before anything is written, for whatever it refuses.
  RunPlan(const Scene& scene, const RunOptions& options);
  RunPlan(const RunPlan&) = delete;
  RunPlan& operator=(const RunPlan&) = delete;

  const Scene& scene;
  const RunOptions& options;
  const Charge charge;
  std::unique_ptr<Engine> engine;
  const DrumGeometry geometry;

  /// What the observers may know besides the frames.
  const RunContext& context() const { return ctx_; }
  /// Every observer, in the order it sees a frame: the health monitor first (a bad frame stops the run before
  /// the others see it), then the flight feed, the meters, the scene's outputs, options.extra_observers.
  const std::vector<Observer*>& observers() const { return observers_; }
  /// Whether every part of the run carries its state (and there is an output directory to write into).
  bool can_checkpoint() const { return can_checkpoint_; }
  /// DIR/checkpoint.msc of the run's output directory ("" without one).
  const std::string& checkpoint_path() const { return checkpoint_path_; }
  /// The checkpoint to continue from (options.resume), matched to this run; empty for a run from the start.
  const std::optional<Checkpoint>& resume_from() const { return resume_from_; }
  /// What resume_from()'s header says, typed (set with it).
  const CheckpointInfo& resume_info() const { return resume_info_; }

 private:
  void add_observers();
  void check_checkpoints();

  std::unique_ptr<FlightFeed> flights_;  ///< one flight tracker, shared by the tracker and the impact map
  RunContext ctx_;
  std::vector<std::unique_ptr<Observer>> owned_;
  std::vector<Observer*> observers_;
  bool can_checkpoint_ = false;
  std::string checkpoint_path_;
  std::optional<Checkpoint> resume_from_;
  CheckpointInfo resume_info_;
};

/// An output interval of the scene (outputs.*_every_s), for the one clock rule of check_run_bounds.
struct OutputInterval {
  const char* key;      ///< its dotted key
  double every_s = 0;   ///< its value. s
  bool used = false;    ///< whether this run has that output
};
/// Every output interval of the scene: timeseries, checkpoints, frames, snapshots.
std::vector<OutputInterval> output_intervals(const Scene& scene);
/// The rule, as the keys' allowed text states it.
inline constexpr const char* kIntervalRule = "an interval >= the run's time step (engine.dt_s or the engine's automatic step)";

/// Refuses, before a run starts, what would make it endless: more than run.max_steps steps from t0 to
/// run.duration_s at the step dt (made by `dt_rule`), or an output interval (output_intervals) below dt: set below it, or 10 x below it by default. Throws InputError
/// naming the key and where it was set.
void check_run_bounds(const Scene& scene, double dt, double t0, const std::string& dt_rule);

}  // namespace millsim
