#include "engine/frame_totals.h"

#include <algorithm>
#include <cmath>

namespace millsim {

FrameTotals block_totals(const Frame& f, std::size_t begin, std::size_t end, double g) {
  FrameTotals t;
  t.gravity_m_s2 = g;
  const auto& P = *f.props;
  // A frame without contact counts (none of the engines' frames) has no airborne balls to count.
  const std::vector<std::uint16_t>& touch = f.ball_wall_contacts.empty() ? f.contacts : f.ball_wall_contacts;
  const bool counted = touch.size() >= end, have_contacts = f.contacts.size() >= end;
  for (std::size_t i = begin; i < end; ++i)
    add_particle(t, std::int32_t(i), P.mass_kg[i], P.inertia_kg_m2[i], f.position_m[i], f.velocity_m_s[i], f.omega_rad_s[i],
                 int(i) < P.balls, counted ? int(touch[i]) : -1, have_contacts ? int(f.contacts[i]) : 0);
  return t;
}

void add_block(FrameTotals& t, const FrameTotals& b) {
  t.gravity_m_s2 = b.gravity_m_s2;
  t.mass_kg += b.mass_kg;
  t.kinetic_J += b.kinetic_J;
  t.potential_J += b.potential_J;
  t.angular_momentum_x += b.angular_momentum_x;
  t.gravity_torque_x += b.gravity_torque_x;
  t.mass_moment += b.mass_moment;
  t.finite = t.finite && b.finite;
  t.translational_kinetic_J += b.translational_kinetic_J;
  if (b.max_speed2 > t.max_speed2) t.max_speed2 = b.max_speed2, t.fastest = b.fastest;
  if (b.max_ball_speed2 > t.max_ball_speed2) t.max_ball_speed2 = b.max_ball_speed2, t.fastest_ball = b.fastest_ball;
  t.max_radial2 = std::max(t.max_radial2, b.max_radial2);
  t.max_abs_x = std::max(t.max_abs_x, b.max_abs_x);
  t.ball_speed_sum_m_s += b.ball_speed_sum_m_s;
  t.airborne_balls += b.airborne_balls;
  t.airborne_above_axis += b.airborne_above_axis;
  t.highest_airborne_z_m = std::max(t.highest_airborne_z_m, b.highest_airborne_z_m);
  t.contact_sum += b.contact_sum;
}

FrameTotals frame_totals(const Frame& f, double g) {
  if (f.totals_valid && f.totals.gravity_m_s2 == g) return f.totals;
  FrameTotals t;
  t.gravity_m_s2 = g;
  for (std::size_t b = 0; b < f.size(); b += kFrameTotalsBlock) add_block(t, block_totals(f, b, std::min(f.size(), b + kFrameTotalsBlock), g));
  return t;
}

}  // namespace millsim
