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

bool shell_lifting_half(double y, double z) {
  // theta = atan2(a, b) with a = -y, b = -z, in degrees mapped to [0, 360). Where |a| > 1e-6 |b| the angle
  // atan2(a, b) lies at least ~1e-6 rad from 0 and from +-pi, so its rounding cannot reach the boundary:
  // theta < 180 exactly when a > 0. Nearer the line through C and the top (a tiny a, a signed zero) the
  // rounding decides, and the arctangent does.
  const double a = -y, b = -z;
  if (a > 1e-6 * std::abs(b)) return true;
  if (a < -1e-6 * std::abs(b)) return false;
  return shell_theta_deg(y, z) < 180.0;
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
