// PaperClaims: every qualitative statement the paper makes about its simulation, judged on a study's runs:
// the simulated value, its standard error, the theory's value, and "holds", "does not hold" or "not
// resolved" (the difference is not clear of zero, or of the tolerance, at two standard errors).
//
// The paper's statements (Sect. 3 of Part I): the outer balls' trajectories (detachment) agree with the
// theory; the simulated power matches the measured one (its Table 3 is lost: Bond's power of the mill
// stands for it); the DEM's bed is lower, so |z| of the collision point D is larger than the theory's; ball
// C's flight is shorter; the detachment velocity v_y is larger and |y| of the detachment point G smaller;
// |y| and |z| of D are larger, the rise of |y| the greater; B's y is larger and |z| smaller; theta of B lies
// below the theory's at every fill level; and theta falls as the fill level rises.
#pragma once

#include <string>
#include <vector>

#include "report/study_report.h"

namespace millsim {

struct PaperClaim {
  std::string claim;   ///< the statement, in the paper's terms
  std::string where;   ///< the fill level(s) it is judged at, e.g. "5 %" or "all"
  double simulated = 0, se = 0, theory = 0;  ///< in `unit`; se NaN: not available
  std::string unit;
  std::string verdict;  ///< "holds", "does not hold", "not resolved"
  std::string note;     ///< how it was judged
};

/// The statements judged on the study's cases (sorted by fill level).
std::vector<PaperClaim> paper_claims(const std::vector<StudyCase>& cases);

/// A markdown table of the claims, for report.md.
std::string paper_claims_markdown(const std::vector<PaperClaim>& claims);

}  // namespace millsim
