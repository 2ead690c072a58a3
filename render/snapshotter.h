// Snapshotter: the observer that renders pictures during a run, on a simulated-time clock (a picture
// whenever simulated time passes the next multiple of outputs.snapshots.every_s, not every N steps):
// DIR/snapshots/frame_000123.png, numbered from 0 in order. Settings from the scene's
// [outputs.snapshots]; the look is that of `millsim render`. Adds "snapshots_written" to the summary.
#pragma once

#include <memory>

#include "observe/observer.h"
#include "observe/sim_clock.h"
#include "render/frame_renderer.h"
#include "render/render_options.h"

namespace millsim::render {

class Snapshotter final : public Observer {
 public:
  /// Takes its settings from the run's scene in begin(); nothing is done before that.
  Snapshotter() = default;
  /// Creates DIR/snapshots and the renderer (RunError naming what failed if OSMesa cannot make a
  /// context) and renders the initial frame if its time is on the clock. Writes nothing when
  /// ctx.out_dir is "".
  void begin(const RunContext& ctx, const Frame& initial) override;
  /// Renders and writes a picture when the frame's time has passed the next multiple of every_s.
  void observe(const Frame& f) override;
  /// Adds "snapshots_written" (the number of pictures written) to the summary.
  void finish(Measurements& summary, bool partial) override;
  bool checkpointable() const override { return true; }
  void save(StateWriter& w) const override;
  /// As begin(), without rendering the frame (it was seen before the checkpoint).
  void resume(const RunContext& ctx, const Frame& f, StateReader& r) override;

 private:
  void write(const Frame& f);
  const RunContext* ctx_ = nullptr;
  std::unique_ptr<FrameRenderer> renderer_;
  RenderOptions options_;
  std::string dir_;
  SimClock clock_;  // multiples of outputs.snapshots.every_s
  int written_ = 0;
};

}  // namespace millsim::render
