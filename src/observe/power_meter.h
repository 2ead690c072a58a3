// PowerMeter: drum torque and power from the contact impulses, and the torque-balance check
//   torque on the drum = gravity torque of the charge - dL/dt of the charge   (about the mill axis)
// on every output interval; writes timeseries.csv and, at the end, its figure timeseries.png (gnuplot).
#pragma once

#include <memory>
#include <vector>

#include "observe/charge_state.h"
#include "observe/observer.h"
#include "observe/sim_clock.h"
#include "util/output.h"

namespace millsim {

class PowerMeter final : public Observer {
 public:
  void begin(const RunContext& ctx, const Frame& initial) override;
  void observe(const Frame& f) override;
  FrameParts reads(const Frame&) const override { return FrameParts::totals; }  ///< the frame's totals only
  void finish(Measurements& summary, bool partial) override;
  bool checkpointable() const override { return true; }
  void save(StateWriter& w) const override;
  void resume(const RunContext& ctx, const Frame& f, StateReader& r) override;

  /// Mean drum torque over the statistics window. N m
  double mean_torque_Nm() const { return window_time_ > 0 ? torque_int_ / window_time_ : 0.0; }
  /// Relative torque-balance error over the statistics window (docs/power.md).
  double balance_rel_error() const;

 private:
  struct Interval {
    double t0 = 0, time = 0, torque_int = 0, gravity_int = 0, L0 = 0;
  };
  void close_interval(const Frame& f, const ChargeSums& sums);

  const Scene* scene_ = nullptr;
  std::string dir_;  // the run's output directory ("" = no files); from the run context, not checkpointed
  std::unique_ptr<AtomicFile> csv_;
  double prev_gravity_torque_ = 0;  // of the previous frame: the step's impulses act at its start
  Interval cur_;
  SimClock row_clock_;  // timeseries.csv rows: every outputs.timeseries_every_s from the initial time
  // Statistics window (t >= startup_s).
  bool window_open_ = false;
  double window_time_ = 0, torque_int_ = 0, gravity_int_ = 0, L_window0_ = 0, L_last_ = 0;
  double kinetic_sum_ = 0, com_y_sum_ = 0, com_z_sum_ = 0;
  long window_steps_ = 0;
  double max_interval_error_ = 0;
  double last_time_ = 0;
  // Block means of the drum torque over the window (blocks of a quarter revolution), for the spread.
  double block_len_s_ = 0, block_time_ = 0, block_torque_int_ = 0;  // s, s, N m s
  std::vector<double> block_torque_;                                // N m
};

}  // namespace millsim
