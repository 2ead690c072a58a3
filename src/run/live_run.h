// LiveRun: a RunPlan (run/run_plan.h) in motion. It begins the observers or takes up the plan's checkpoint,
// steps the engine and shows each frame to the observers, completed to what they read, until the run's end,
// an interrupt (run/interrupt.h), RunOptions::stop_at_s or a failed health check; it writes checkpoints on the
// way (outputs.checkpoint_every_s, and at the end of settling) and leaves one when it stops early.
#pragma once

#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "observe/sim_clock.h"
#include "run/run_options.h"
#include "run/run_plan.h"
#include "util/out_lock.h"

namespace millsim {

class LiveRun {
 public:
  /// Locks options.out_dir (util/out_lock.h: a second run into it is refused; stale temporary files are
  /// swept); a fresh run then clears an earlier run's files from it (run/run_files.h); then begins every observer on the engine's first frame, or restores the engine and observers from
  /// plan.resume_from() (the wall time, start time and earlier resumptions carry on).
  explicit LiveRun(RunPlan& plan);

  /// Steps to the end of the run or until it stops; sets out.partial, interrupted, stopped, failed and failure.
  void advance(RunOutcome& out);
  /// Completes the last frame (for the observers' finish and the state hash) and, as `out` says, leaves a
  /// checkpoint to resume from (an interrupted or stopped run), removes it (a finished one) or keeps the last
  /// good one (a failed one); sets out.checkpoint.
  void leave_checkpoint(RunOutcome& out);

  /// Wall time of the run so far, earlier invocations included. s
  double wall_s() const;
  const std::string& started_utc() const { return started_; }  ///< when the run first started
  const nlohmann::json& resumed() const { return resumed_; }    ///< the times it was resumed (an array)

 private:
  void begin_or_resume();
  /// Completes the frame to the most the observers read of it, then shows it to each.
  void show_frame();
  /// Writes a checkpoint when one is due after a step that went from t_prev_s to the frame's time.
  void checkpoint_if_due(double t_prev_s);
  void write_checkpoint_now(const char* reason);

  std::optional<OutDirLock> lock_;  ///< held while the run writes into options.out_dir
  RunPlan& plan_;
  Engine& engine_;
  double wall_before_ = 0;  ///< wall time of earlier invocations. s
  std::string started_;
  nlohmann::json resumed_ = nlohmann::json::array();
  std::chrono::steady_clock::time_point wall0_;
  SimClock checkpoint_clock_;
};

}  // namespace millsim
