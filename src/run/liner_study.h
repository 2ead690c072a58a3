// LinerStudy: which liner and wall contact make the paper's mill behave as the paper says its charge
// behaved? The paper gives no liner. It states about its empty-mill (fill 0) charge that (1) the outer balls
// cataract, (2) their detachment agrees with the theory's (Davis: cos alpha = omega^2 R / g), (3) ball C
// "clings to the wall" up to its detachment, and (4) the mill draws a power of the industrial order (Bond).
// The study runs the 0 % scene over a table of liners (a bare faceted shell at three wall frictions, with
// and without rolling resistance; shallow bars; the 24 x 6 x 8 cm bars the paper scenes used so far; three wave
// liners) and
// judges each against those four statements only: never against the theta trend it then produces.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "observe/flight_tracker.h"
#include "observe/measurements.h"
#include "scene/scene.h"

namespace millsim {

/// One liner and wall contact of the table.
struct LinerVariant {
  std::string name;               ///< folder name, e.g. "bare_mu0.8_roll"
  std::string what;               ///< one line for the report
  std::vector<std::string> sets;  ///< the scene overrides that make it
};

/// The table of liners the study runs (the list).
std::vector<LinerVariant> liner_variants();

/// What one run of a liner measured, and the four statements judged.
struct LinerResult {
  LinerVariant variant;
  Scene scene;
  Measurements summary;
  std::optional<Flight> ball_c;  ///< ball C's first flight after start-up
  double theory_detach_deg = 0;  ///< the theory's detachment angle (shell angle from C). deg
  double theory_theta_deg = 0;   ///< the theory's theta of B. deg
  double bond_kW = 0;            ///< Bond's power of the full mill. kW
  double hogg_kW = 0;            ///< Hogg & Fuerstenau's, at the measured centre-of-mass angle. kW
  // The paper's statements, judged (see liner_criteria in the .cpp for the bounds).
  bool cataracting = false;         ///< regime "cataracting"
  bool detachment_near = false;     ///< median detachment within kDetachToleranceDeg of the theory
  bool ball_c_rides = false;        ///< ball C's first flight leaves within kBallCToleranceDeg of the theory
  bool power_industrial = false;    ///< full-mill power within kPowerBand of Bond's
  bool meets_all() const { return cataracting && detachment_near && ball_c_rides && power_industrial; }
  double wall_s = 0;                ///< the run's wall time. s
};

inline constexpr double kDetachToleranceDeg = 5.0;  ///< "detachment matched the theory". deg
inline constexpr double kBallCToleranceDeg = 10.0;  ///< ball C's single flight: a looser bound. deg
inline constexpr double kPowerBand = 0.25;          ///< power within +-25 % of Bond's (the industrial order). 1

/// Fills the theory, powers and judgements of a result whose scene, summary and ball_c are set.
void judge_liner(LinerResult& r);

/// Writes liners.csv, liners.png (detachment and theta_B per liner against the theory) and liners.md into
/// dir; returns the names of the liners that meet all four statements, best first (detachment closest to
/// the theory, then power closest to Bond's).
std::vector<std::string> write_liner_report(const std::string& dir, const std::vector<LinerResult>& results, const std::string& engine);

}  // namespace millsim
