// Theory outputs: the table of the paper's Table 1 (CSV and printed) and Fig. 3 (theta against fill).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "theory/theory.h"

namespace millsim {

/// Theory points for a list of fill levels (in percent).
std::vector<TheoryPoint> theory_table(const Scene& scene, const std::vector<double>& fills_pct, CosAlphaRounding rounding);

/// Prints the table aligned, with the rounding it used.
void print_theory_table(std::ostream& os, const std::vector<TheoryPoint>& rows, CosAlphaRounding rounding);

/// Writes DIR/<csv_name> (header kTheoryCsvHeader), DIR/theory_curve.csv (theta over 0 .. the largest
/// fill below the axis, 0.5 % steps) and DIR/fig3_theta_theory.png.
void write_theory_outputs(const Scene& scene, const std::vector<TheoryPoint>& rows, CosAlphaRounding rounding, const std::string& dir,
                          const std::string& csv_name);

}  // namespace millsim
