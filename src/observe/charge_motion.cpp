#include "observe/charge_motion.h"

#include <algorithm>

#include "engine/frame_totals.h"

namespace millsim {

void ChargeMotion::begin(const RunContext& ctx, const Frame&) { scene_ = &ctx.scene; }

void ChargeMotion::observe(const Frame& f) {
  if (!in_statistics_window(*scene_, f.time_s)) return;
  const auto& P = *f.props;
  if (P.balls == 0) return;
  // The frame's totals: the engine sums them with its steps (the DEM on its threads).
  const FrameTotals t = frame_totals(f, scene_->run.gravity_m_s2);
  max_airborne_z_ = std::max(max_airborne_z_, t.highest_airborne_z_m);
  airborne_sum_ += double(t.airborne_balls) / P.balls;
  above_sum_ += double(t.airborne_above_axis) / P.balls;
  speed_sum_ += t.ball_speed_sum_m_s / P.balls;
  ++frames_;
}

void ChargeMotion::finish(Measurements& j, bool) {
  j.put_number("airborne_ball_fraction", frames_ ? airborne_sum_ / frames_ : 0.0, NAN, frames_);
  j.put_number("cataracting_ball_fraction", cataracting_fraction(), NAN, frames_);
  j.put_number("highest_cataract_z_m", max_airborne_z_ > -1e300 ? max_airborne_z_ : 0.0);
  j.put_number("mean_ball_speed_m_s", frames_ ? speed_sum_ / frames_ : 0.0, NAN, frames_);
}

void ChargeMotion::save(StateWriter& w) const {
  w.put("motion.frames", frames_);
  for (double v : {airborne_sum_, above_sum_, max_airborne_z_, speed_sum_}) w.put("motion.sum", v);
}

void ChargeMotion::resume(const RunContext& ctx, const Frame& f, StateReader& r) {
  begin(ctx, f);
  r.get("motion.frames", frames_);
  for (double* v : {&airborne_sum_, &above_sum_, &max_airborne_z_, &speed_sum_}) r.get("motion.sum", *v);
}

}  // namespace millsim
