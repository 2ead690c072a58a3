// LandingClasses: where the tracked balls land, split by the landing point's place on the shell.
//
// The landing angle theta_B (the shell point B nearest the collision point D; angles from the bottom point C
// in the rotation direction, on the tracker's branch [90, 450): 367 is 7 deg past C) is a mixture: balls
// that fall on the charge before its toe, beside the falling shell (the paper's B), and balls thrown past
// the bottom point onto the bed that rises with the shell. The classes:
//   toe side  [90, 360)   before C: the charge's toe region and the falling shell (the paper's B, 331.7 deg);
//   past C    [360, 390)  the bed within 30 deg past the bottom point;
//   rising    [390, 450)  30-90 deg up the rising side, where short throws from low detachment land.
// Their weights move with the fill level, so a median over all landings can move while every class stays.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "observe/flight_tracker.h"
#include "observe/measurements.h"

namespace millsim {

enum class LandingClass { Toe, PastC, Rising };
inline constexpr int kLandingClasses = 3;

/// The class of a landing angle on the branch [90, 450). deg
LandingClass landing_class(double theta_b_unwrapped_deg);
/// "toe", "past_c" or "rising".
const char* landing_class_name(LandingClass c);

/// Bandwidth of the Gaussian kernel whose density's peak is a class's mode. deg
inline constexpr double kLandingModeBandwidthDeg = 2.0;

/// One class's landings.
struct LandingClassStats {
  int count = 0;
  double fraction = 0;     ///< of all landing flights. 1
  double fraction_se = 0;  ///< binomial standard error sqrt(p (1 - p) / n). 1
  double median_deg = 0;   ///< median theta_B on the branch [90, 450) (NaN without landings). deg
  double median_se_deg = 0;  ///< from the IQR (util/stats.h median_se). deg
  double mode_deg = 0;     ///< peak of the kernel density (kLandingModeBandwidthDeg), branch [90, 450). deg
};

/// The landings of a set of flights split by class, and the detachment distribution of all of them.
struct LandingSplit {
  int flights = 0;   ///< all flights
  int landings = 0;  ///< flights whose D lies below the axis
  std::array<LandingClassStats, kLandingClasses> classes{};
  double detach_median_deg = 0, detach_q1_deg = 0, detach_q3_deg = 0;  ///< branch [-90, 270) (NaN without flights). deg
};

/// Splits `flights` (each counted; landings those with lands_below_axis).
LandingSplit split_landings(const std::vector<Flight>& flights);

/// The peak of a Gaussian kernel density of the angles (same branch as given), on a 0.1 deg grid; NaN for
/// none. deg
double angle_mode_deg(const std::vector<double>& angles_deg, double bandwidth_deg);

/// Publishes the split as the theta_B_<class>_{fraction, median_deg, mode_deg} and detach_theta_q1/q3_deg
/// measurements (angles wrapped to [0, 360) as every summary angle).
void put_landing_split(Measurements& j, const LandingSplit& s);

}  // namespace millsim
