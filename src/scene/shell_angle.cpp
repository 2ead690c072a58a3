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

double shell_theta_unwrapped_deg(double deg) {
  if (!std::isfinite(deg)) return deg;
  double t = std::fmod(deg, 360.0);
  if (t < 0) t += 360.0;
  return t < 90.0 ? t + 360.0 : t;
}

double shell_angle_gap_deg(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

}  // namespace millsim
