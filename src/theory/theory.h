// The paper's theory (Sect. 2): one outermost ball rides the shell to the detachment point G, flies a
// parabola, and hits the static bed surface at D; the shell point B nearest to D vibrates most.
// All points are (y, z) in the mill frame (see scene.h); theta is measured from the bottom point C in
// the direction of the shell's rotation (scene/shell_angle.h).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "scene/scene.h"
#include "scene/shell_angle.h"  // shell_theta_deg: the angle theta of the theory and the observers
#include "scene/static_bed.h"

namespace millsim {

/// How cos(alpha) = omega^2 R / g is evaluated.
enum class CosAlphaRounding {
  Exact,  ///< the exact value (default)
  Paper   ///< as the paper evidently did: cos alpha, the bed surface z and D rounded to 0.01 (0.6039 -> 0.60)
};
const char* rounding_name(CosAlphaRounding r);

/// Result of the theory for one fill level.
struct TheoryPoint {
  double fill_pct = 0;          ///< fill level, Eq. (1). %
  StaticBed bed;                ///< static bed (height CH, surface AE)
  double cos_alpha = 0;         ///< cos of the detachment angle alpha (from the upward vertical). 1
  double alpha_deg = 0;         ///< detachment angle from the upward vertical. deg
  double detach_theta_deg = 0;  ///< shell angle of G from C in the rotation direction (180 - alpha). deg
  Eigen::Vector2d G{0, 0};      ///< detachment point (y, z). m
  Eigen::Vector2d vG{0, 0};     ///< launch velocity (omega R, tangent to the shell). m/s
  Eigen::Vector2d D{0, 0};      ///< collision point (y, z). m
  Eigen::Vector2d B{0, 0};      ///< nearest shell point R D / |D|. m
  double theta_deg = 0;         ///< shell angle of B. deg
  double flight_time_s = 0;     ///< time from G to D. s
  double impact_speed_m_s = 0;  ///< speed at D. m/s
  double drop_height_m = 0;     ///< height of the parabola's apex above D. m
  bool lands_on_bed = true;     ///< false: the parabola meets the shell before the bed surface
};

/// Detachment condition of the theory (Davis): cos(alpha) = omega^2 R / g, clamped to [-1, 1].
double detachment_cos_alpha(double omega_rad_s, double radius_m, double gravity_m_s2, CosAlphaRounding r);

/// Theory of the scene's mill and ball load at one fill level (fraction).
TheoryPoint theory_at_fill(const Scene& scene, double fill_fraction, CosAlphaRounding rounding);

/// The CSV header of theory.csv / table1_theory.csv (columns in docs/outputs.md).
extern const char* const kTheoryCsvHeader;
/// One CSV row (matching kTheoryCsvHeader) of a theory point computed with cos(alpha) rounding `r`.
std::string theory_csv_row(const TheoryPoint& p, CosAlphaRounding r);

}  // namespace millsim
