#include "observe/overlap_meter.h"

#include <cmath>

#include "util/format.h"

namespace millsim {

void OverlapMeter::begin(const RunContext& ctx, const Frame&) { scene_ = &ctx.scene; }

void OverlapMeter::observe(const Frame& f) {
  if (in_statistics_window(*scene_, f.time_s)) tally_.add(f.overlaps);
}

std::string OverlapMeter::warning() const {
  std::string w;
  const double bound = scene_->run.warn_overlap_p99_rel;
  for (int t = 0; t < kPairTypeCount; ++t) {
    const PairType pt = PairType(t);
    const double p99 = tally_.quantile(pt, 0.99);
    if (!(p99 > bound)) continue;
    w += std::string(w.empty() ? "" : "; ") + pair_type_name(pt) + " contacts' 99th-percentile overlap is " + format_significant(p99, 3) +
         " of the smaller radius";
  }
  if (!w.empty()) w += " (above run.warn_overlap_p99_rel = " + format_significant(bound, 3) + "): the contacts are too soft or the step too long";
  return w;
}

void OverlapMeter::finish(Measurements& j, bool) {
  for (int t = 0; t < kPairTypeCount; ++t) {
    const PairType pt = PairType(t);
    const std::string p = std::string("overlap_") + pair_type_name(pt);
    const std::uint64_t n = tally_.total(pt);
    j.put_count(p + "_contact_steps", std::int64_t(n));
    j.put_number(p + "_median_rel", tally_.quantile(pt, 0.5), NAN, std::int64_t(n));
    j.put_number(p + "_p99_rel", tally_.quantile(pt, 0.99), NAN, std::int64_t(n));
    j.put_number(p + "_max_rel", n ? tally_.max_rel[size_t(t)] : NAN, NAN, std::int64_t(n));
  }
  j.put_text("overlap_warning", warning());
}

void OverlapMeter::save(StateWriter& w) const { w.put("overlaps.tally", tally_); }

void OverlapMeter::resume(const RunContext& ctx, const Frame& f, StateReader& r) {
  begin(ctx, f);
  r.get("overlaps.tally", tally_);
}

}  // namespace millsim
