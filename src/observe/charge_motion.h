// ChargeMotion: how much of the charge flies, and how high, averaged over the statistics window.
// A ball is airborne when it touches nothing (no particle, no wall) in a frame; it cataracts when it
// is airborne above the mill axis (z > 0).
#pragma once

#include "observe/observer.h"

namespace millsim {

class ChargeMotion final : public Observer {
 public:
  void begin(const RunContext& ctx, const Frame& initial) override;
  void observe(const Frame& f) override;
  FrameParts reads(const Frame&) const override { return FrameParts::totals; }  ///< the frame's totals only
  void finish(Measurements& summary, bool partial) override;
  bool checkpointable() const override { return true; }
  void save(StateWriter& w) const override;
  void resume(const RunContext& ctx, const Frame& f, StateReader& r) override;

  /// Mean fraction of balls airborne above the mill axis.
  double cataracting_fraction() const { return frames_ ? above_sum_ / frames_ : 0.0; }

 private:
  const Scene* scene_ = nullptr;
  long frames_ = 0;
  double airborne_sum_ = 0, above_sum_ = 0;
  double max_airborne_z_ = -1e300;
  double speed_sum_ = 0;
};

}  // namespace millsim
