// TheoryFillTable: what `millsim theory` makes of a scene, the paper's theory (Sect. 2) at a list of fill
// levels: the inputs checked (a gravity for the flights, fills with the bed surface below the axis), the
// table printed (report/theory_report.h) and DIR/theory.csv, theory_curve.csv and fig3_theta_theory.png.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "scene/scene.h"
#include "theory/theory.h"

namespace millsim {

/// Parses "exact" or "paper"; anything else is refused naming `option`.
CosAlphaRounding parse_cos_alpha_rounding(const std::string& text, const std::string& option);

/// Refuses (InputError) a scene without gravity (the theory's flights are parabolas under it: no
/// detachment, no flight, no figure), and fill levels outside 0 to the largest with the bed surface below
/// the mill axis, naming `option`. %
void check_theory_fills(const Scene& scene, const std::vector<double>& fills_pct, const std::string& option);

/// Prints the scene's mill and speed and the table of the theory at `fills_pct`, and writes its outputs
/// into `dir` (made if missing), naming them on `out`.
void report_theory(const Scene& scene, const std::vector<double>& fills_pct, CosAlphaRounding rounding, const std::string& dir, std::ostream& out);

}  // namespace millsim
