// Observer: reads frames, owns only its accumulators, writes its files and summary fields at the end.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "engine/drum_geometry.h"
#include "engine/engine.h"
#include "engine/frame.h"
#include "scene/scene.h"

namespace millsim {

/// What every observer may know about the run besides the frames.
struct RunContext {
  const Scene& scene;
  const DrumGeometry& geometry;
  EngineInfo engine;
  std::string out_dir;  ///< "" = write no files (summary fields only)
};

class Observer {
 public:
  virtual ~Observer() = default;
  /// Called once with the initial frame (before the first step).
  virtual void begin(const RunContext& ctx, const Frame& initial) {
    (void)ctx;
    (void)initial;
  }
  /// Called after every step.
  virtual void observe(const Frame& f) = 0;
  /// Writes the observer's files (when ctx.out_dir is set) and adds its fields to the summary.
  /// `partial` is true when the run ended early (interrupted or stopped by a health check).
  virtual void finish(nlohmann::json& summary, bool partial) = 0;
};

/// Time-window helper: true when t lies in the statistics window (after the scene's start-up interval).
inline bool in_statistics_window(const Scene& s, double t) { return t >= s.run.startup_s; }

}  // namespace millsim
