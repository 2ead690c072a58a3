// ResolutionPlan: what it takes to resolve the paper's trend. From a study's own runs — each fill level's
// landing flights, the IQR of their theta_B, its statistics window and its wall time per simulated second —
// how long each run must rotate for the weighted slope of theta_B against fill to have a standard error of
// kTargetSlopeSe (0.1 deg per %, a third of the theory's slope), and what that costs. The standard error of
// a median falls as 1/sqrt(flights) and the flights grow with the rotation time (or the slice length, or
// the seeds run side by side), so every window is scaled by one factor, (SE now / target)^2.
#pragma once

#include <string>
#include <vector>

#include "report/study_report.h"

namespace millsim {

inline constexpr double kTargetSlopeSe = 0.1;  ///< target standard error of the theta_B slope. deg per % fill

struct ResolutionPlan {
  bool ok = false;               ///< two fill levels or more with landing flights and a standard error
  double slope = 0, slope_se = 0;  ///< the study's weighted slope of theta_B and its error from the points' own errors. deg per %
  double slope_se_lack_of_fit = 0;  ///< the same error scaled by sqrt(chi2/dof) (lack of fit), which more statistics do not shrink. deg per %
  double chi2_per_dof = 0;          ///< of the line (NaN for two fill levels). 1
  double factor = 0;             ///< (slope_se / target)^2: how many times the statistics each run needs. 1
  struct Fill {
    double fill_pct = 0;           ///< %
    long flights_now = 0;          ///< landing flights in this run
    double flights_needed = 0;     ///< factor x flights_now
    double window_now_s = 0;       ///< statistics window of this run. s
    double rotation_needed_s = 0;  ///< run.duration_s for the target: start-up + factor x window. s
    double revolutions_needed = 0; ///< revolutions in that window. 1
    double wall_needed_s = 0;      ///< at this run's wall s per simulated s, settling included. s
  };
  std::vector<Fill> fills;
  double wall_total_s = 0;  ///< sum of the runs' wall times (divide by the runs in parallel). s
};

ResolutionPlan plan_resolution(const std::vector<StudyCase>& cases);

/// The plan as a report section (markdown).
std::string resolution_plan_markdown(const ResolutionPlan& p, int jobs);

}  // namespace millsim
