#include "observe/charge_state.h"

#include "engine/frame_totals.h"

namespace millsim {

ChargeSums charge_sums(const Frame& f, double g) {
  const FrameTotals t = frame_totals(f, g);
  ChargeSums s;
  s.mass_kg = t.mass_kg;
  s.kinetic_J = t.kinetic_J;
  s.potential_J = t.potential_J;
  s.angular_momentum_x = t.angular_momentum_x;
  s.gravity_torque_x = t.gravity_torque_x;
  if (s.mass_kg > 0) s.com_m = t.mass_moment / s.mass_kg;
  return s;
}

}  // namespace millsim
