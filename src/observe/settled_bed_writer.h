// SettledBedWriter: with outputs.settled_bed, writes DIR/settled_bed.msf, the frame that ends settling (the
// first frame at t >= -dt/2: the drum still at rest), for other runs of the same mill, charge and seed to
// start from (run.bed, charge/settled_bed.h). A run that itself starts from a bed writes none.
#pragma once

#include "observe/observer.h"

namespace millsim {

class SettledBedWriter final : public Observer {
 public:
  void begin(const RunContext& ctx, const Frame& initial) override;
  void observe(const Frame& f) override;
  void finish(Measurements& summary, bool partial) override;
  bool checkpointable() const override { return true; }
  void save(StateWriter& w) const override;
  void resume(const RunContext& ctx, const Frame& f, StateReader& r) override;

 private:
  const RunContext* ctx_ = nullptr;
  bool done_ = false;  // written, or not to be written (the run did not settle)
};

}  // namespace millsim
