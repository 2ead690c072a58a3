// FrameWriter: particle frames on a simulated-time clock (a frame whenever simulated time passes the next
// multiple of outputs.frames_every_s): DIR/frames/frame_000123.msf and, if outputs.vtk, the ParaView files
// frame_000123.vtp (particles), drum_000123.vtp (the drum posed at the frame's drum angle) and, at the end
// of the run (a partial run's too), frames.pvd listing them by simulated time (io/vtk_writer.h).
#pragma once

#include <vector>

#include "engine/drum_mesh.h"
#include "io/vtk_writer.h"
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

  /// The collection of the frames written so far: frame k is frame_<k>.vtp (part 0) and drum_<k>.vtp (part 1) at frame_times_s_[k].
  std::vector<PvdDataSet> collection() const;

 private:
  void write(const Frame& f);
  const RunContext* ctx_ = nullptr;
  std::string dir_;
  SimClock clock_;  // multiples of outputs.frames_every_s
  bool vtk_ = false;
  VtkEncoding encoding_ = VtkEncoding::Binary;
  DrumMesh drum_;  // at drum angle 0
  // The run's record of its frames (a restarted run carries both on): frame k is frame_<k, 6 digits>.* at
  // simulated time frame_times_s_[k]; written_ == frame_times_s_.size().
  int written_ = 0;                    // frames written
  std::vector<double> frame_times_s_;  // simulated time of each written frame, in order. s
};

}  // namespace millsim
