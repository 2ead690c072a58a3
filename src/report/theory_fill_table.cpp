#include "report/theory_fill_table.h"

#include "report/theory_report.h"
#include "scene/static_bed.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim {

CosAlphaRounding parse_cos_alpha_rounding(const std::string& text, const std::string& option) {
  if (text != "exact" && text != "paper") throw InputError(option + ": '" + text + "' is not allowed; allowed: exact, paper");
  return text == "paper" ? CosAlphaRounding::Paper : CosAlphaRounding::Exact;
}

void check_theory_fills(const Scene& scene, const std::vector<double>& fills_pct, const std::string& option) {
  if (!(scene.run.gravity_m_s2 > 0))
    throw InputError(scene.where("run.gravity_m_s2") + ": run.gravity_m_s2: " + std::to_string(scene.run.gravity_m_s2) +
                     " m/s^2 gives the theory no flight; allowed: a gravity > 0 m/s^2 for millsim theory");
  const double fmax = 100 * max_fill_below_axis(scene);
  for (double f : fills_pct)
    if (!(f >= 0 && f <= fmax))
      throw InputError(option + ": " + std::to_string(f) + " % is out of range; allowed: 0 <= fill <= " + std::to_string(fmax) +
                       " % (bed surface below the mill axis)");
}

void report_theory(const Scene& scene, const std::vector<double>& fills_pct, CosAlphaRounding rounding, const std::string& dir, std::ostream& out) {
  const auto rows = theory_table(scene, fills_pct, rounding);
  make_output_dir(dir);
  out << "millsim theory: scene " << scene.source_path << ", R = " << scene.mill.radius_m << " m, omega = " << scene.mill.speed_rad_s << " rad/s ("
      << 100 * scene.speed_fraction_critical() << " % of critical)\n";
  print_theory_table(out, rows, rounding);
  write_theory_outputs(scene, rows, rounding, dir, "theory.csv");
  out << "wrote " << join_path(dir, "theory.csv") << ", " << join_path(dir, "fig3_theta_theory.png") << "\n";
}

}  // namespace millsim
