// Mechanical sums over the charge in a frame (double accumulation whatever the engine's precision).
#pragma once

#include "engine/frame.h"

namespace millsim {

struct ChargeSums {
  double mass_kg = 0;              ///< total mass. kg
  double kinetic_J = 0;            ///< translational + rotational kinetic energy. J
  double potential_J = 0;          ///< gravitational potential energy relative to z = 0. J
  double angular_momentum_x = 0;   ///< x component of the charge's angular momentum about O (orbital + spin). kg m^2/s
  double gravity_torque_x = 0;     ///< x component of the torque of gravity about O, -g sum m y. N m
  Eigen::Vector3d com_m{0, 0, 0};  ///< centre of mass. m
};

/// Sums over all particles of a frame (its FrameTotals: the engine's where it summed them).
ChargeSums charge_sums(const Frame& f, double gravity_m_s2);

}  // namespace millsim
