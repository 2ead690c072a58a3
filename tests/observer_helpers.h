// Helpers for observer tests: an observer fed hand-made frames, as a run would feed it, without an engine.
#pragma once

#include <functional>

#include "engine/drum_geometry.h"
#include "observe/measurements.h"
#include "observe/observer.h"

namespace millsim::test {

/// Feeds the observer frame_of(0) to begin() and frame_of(1) .. frame_of(steps) to observe() in the scene's
/// mill (no output files), and returns the summary fields finish() writes.
inline Measurements observe_frames(Observer& o, const Scene& scene, int steps, const std::function<Frame(int)>& frame_of) {
  const DrumGeometry geometry = make_drum_geometry(scene);
  const RunContext ctx{scene, geometry, EngineInfo{}, "", nullptr};
  o.begin(ctx, frame_of(0));
  for (int k = 1; k <= steps; ++k) o.observe(frame_of(k));
  Measurements m;
  o.finish(m, false);
  return m;
}

}  // namespace millsim::test
