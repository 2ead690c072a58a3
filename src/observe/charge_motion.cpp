#include "observe/charge_motion.h"

#include <algorithm>

namespace millsim {

AirborneCount count_airborne(const Frame& f) {
  AirborneCount c;
  // Airborne: touching no ball and no wall (coal does not hold a ball up; see Frame::ball_wall_contacts).
  const auto& touch = f.ball_wall_contacts.empty() ? f.contacts : f.ball_wall_contacts;
  for (int i = 0; i < f.props->balls; ++i) {
    if (touch[i] != 0) continue;
    ++c.airborne;
    if (f.position_m[i].z() > 0) {
      ++c.above_axis;
      c.highest_z_m = std::max(c.highest_z_m, f.position_m[i].z());
    }
  }
  return c;
}

void ChargeMotion::begin(const RunContext& ctx, const Frame&) { scene_ = &ctx.scene; }

void ChargeMotion::observe(const Frame& f) {
  if (!in_statistics_window(*scene_, f.time_s)) return;
  const auto& P = *f.props;
  if (P.balls == 0) return;
  double speed = 0;
  for (int i = 0; i < P.balls; ++i) speed += f.velocity_m_s[i].norm();
  const AirborneCount c = count_airborne(f);
  max_airborne_z_ = std::max(max_airborne_z_, c.highest_z_m);
  airborne_sum_ += double(c.airborne) / P.balls;
  above_sum_ += double(c.above_axis) / P.balls;
  speed_sum_ += speed / P.balls;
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
