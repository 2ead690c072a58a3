// RunOptions and RunOutcome: what a caller asks of one run (run/runner.h) besides its scene, and what it gets
// back.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "charge/charge.h"
#include "engine/engine.h"
#include "observe/measurements.h"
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

}  // namespace millsim
