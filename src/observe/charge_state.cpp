#include "observe/charge_state.h"

namespace millsim {

ChargeSums charge_sums(const Frame& f, double g) {
  ChargeSums s;
  const auto& P = *f.props;
  Eigen::Vector3d mr(0, 0, 0);
  for (size_t i = 0; i < f.size(); ++i) {
    const double m = P.mass_kg[i];
    const Eigen::Vector3d& r = f.position_m[i];
    const Eigen::Vector3d& v = f.velocity_m_s[i];
    const Eigen::Vector3d& w = f.omega_rad_s[i];
    s.mass_kg += m;
    s.kinetic_J += 0.5 * m * v.squaredNorm() + 0.5 * P.inertia_kg_m2[i] * w.squaredNorm();
    s.potential_J += m * g * r.z();
    s.angular_momentum_x += m * (r.y() * v.z() - r.z() * v.y()) + P.inertia_kg_m2[i] * w.x();
    s.gravity_torque_x += -g * m * r.y();
    mr += m * r;
  }
  if (s.mass_kg > 0) s.com_m = mr / s.mass_kg;
  return s;
}

}  // namespace millsim
