// FrameWriter: particle frames on a simulated-time clock (a frame whenever simulated time passes the next
// multiple of outputs.frames_every_s): DIR/frames/frame_000123.msf and, if outputs.vtk, .vtk.
#pragma once

#include "observe/observer.h"
#include "observe/sim_clock.h"

namespace millsim {

class FrameWriter final : public Observer {
 public:
  void begin(const RunContext& ctx, const Frame& initial) override;
  void observe(const Frame& f) override;
  void finish(Measurements& summary, bool partial) override;
  bool checkpointable() const override { return true; }
  void save(StateWriter& w) const override;
  void resume(const RunContext& ctx, const Frame& f, StateReader& r) override;

 private:
  void write(const Frame& f);
  const RunContext* ctx_ = nullptr;
  std::string dir_;
  SimClock clock_;  // multiples of outputs.frames_every_s
  int written_ = 0;
};

}  // namespace millsim
