// OverlapMeter: how deep the contacts overlap, per pair type, over the statistics window: the median, the
// 99th percentile and the maximum of overlap / the smaller radius over every touching contact at every step
// (a contact that touches for n steps counts n times), from the engines' per-step histograms
// (Frame::overlaps). Where a pair type's 99th percentile passes run.warn_overlap_p99_rel, the summary says so
// in `overlap_warning` (and `millsim run` prints it). The health monitor's run.max_overlap_rel stops a run at
// any single step; this meter judges the distribution.
#pragma once

#include <string>

#include "engine/overlap_histogram.h"
#include "observe/observer.h"

namespace millsim {

class OverlapMeter final : public Observer {
 public:
  void begin(const RunContext& ctx, const Frame& initial) override;
  void observe(const Frame& f) override;
  FrameParts reads(const Frame&) const override { return FrameParts::totals; }  ///< the frame's histogram only
  void finish(Measurements& summary, bool partial) override;
  bool checkpointable() const override { return true; }
  void save(StateWriter& w) const override;
  void resume(const RunContext& ctx, const Frame& f, StateReader& r) override;

  /// The sums so far (statistics window only).
  const OverlapTally& tally() const { return tally_; }
  /// The warning the summary carries ("" when every 99th percentile is within the bound).
  std::string warning() const;

 private:
  const Scene* scene_ = nullptr;
  OverlapTally tally_;
};

}  // namespace millsim
