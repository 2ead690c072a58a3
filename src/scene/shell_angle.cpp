#include "scene/shell_angle.h"

#include <cmath>
#include <numbers>

namespace millsim {

double shell_theta_deg(double y, double z) {
  double t = std::atan2(-y, -z) * 180.0 / std::numbers::pi;
  if (t < 0) t += 360.0;
  if (t >= 360.0) t -= 360.0;
  return t;
}

}  // namespace millsim
