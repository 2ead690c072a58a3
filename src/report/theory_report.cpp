#include "report/theory_report.h"

#include <cstdio>
#include <ostream>

#include "scene/static_bed.h"
#include "util/format.h"
#include "util/output.h"
#include "util/plot.h"

namespace millsim {

std::vector<TheoryPoint> theory_table(const Scene& s, const std::vector<double>& fills, CosAlphaRounding r) {
  std::vector<TheoryPoint> rows;
  for (double f : fills) rows.push_back(theory_at_fill(s, f / 100.0, r));
  return rows;
}

void print_theory_table(std::ostream& os, const std::vector<TheoryPoint>& rows, CosAlphaRounding r) {
  char buf[256];
  if (!rows.empty()) {
    const auto& p = rows.front();
    std::snprintf(buf, sizeof buf, "cos(alpha) = %.4f (%s), alpha = %.2f deg from the upward vertical, G = (%.3f, %.3f) m, vG = (%.3f, %.3f) m/s\n",
                  p.cos_alpha, r == CosAlphaRounding::Exact ? "exact omega^2 R / g" : "rounded to 0.01 as in the paper", p.alpha_deg, p.G.x(),
                  p.G.y(), p.vG.x(), p.vG.y());
    os << buf;
  }
  os << "theta: shell angle of B from the bottom point C, in the direction of rotation (deg)\n";
  os << " fill %  bed CH m  surface z m      D_y      D_z      B_y      B_z  theta deg  flight s  impact m/s\n";
  for (const auto& p : rows) {
    std::snprintf(buf, sizeof buf, "%7.1f  %8.3f  %11.3f  %7.3f  %7.3f  %7.3f  %7.3f  %9.2f  %8.3f  %10.3f%s\n", p.fill_pct, p.bed.height_m,
                  p.bed.surface_z_m, p.D.x(), p.D.y(), p.B.x(), p.B.y(), p.theta_deg, p.flight_time_s, p.impact_speed_m_s,
                  p.lands_on_bed ? "" : "  (lands on the shell)");
    os << buf;
  }
}

void write_theory_outputs(const Scene& s, const std::vector<TheoryPoint>& rows, CosAlphaRounding r, const std::string& dir,
                          const std::string& csv_name) {
  AtomicFile csv(join_path(dir, csv_name));
  csv << kTheoryCsvHeader << "\n";
  for (const auto& p : rows) csv << theory_csv_row(p, r) << "\n";
  csv.commit();

  AtomicFile curve(join_path(dir, "theory_curve.csv"));
  curve << "fill_pct,theta_B_deg\n";
  const double fmax = 100 * max_fill_below_axis(s);
  for (double f = 0; f <= fmax + 1e-9; f += 0.5) {
    const TheoryPoint p = theory_at_fill(s, f / 100.0, r);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g,%.4f\n", f, wrap_rounded_deg(p.theta_deg, 4));
    curve << buf;
  }
  curve.commit();

  // UTF-8 labels (pngcairo draws them; enhanced text makes "θ_B" a subscript), the key below the plot,
  // the fill axis from 0.
  std::string script = gnuplot_png_terminal();
  script += "set output outfile\nset datafile separator ','\n";
  script += "set title 'Theory: angular position θ_B of the maximum-vibration point B (cos α " + std::string(rounding_name(r)) + ")'\n";
  script += "set xlabel 'fill level (%, Eq. 1)'\nset ylabel 'θ_B (°, from C in the rotation direction)'\n";
  script += "set grid\nset key below\nset xrange [0:*]\n";
  script +=
      "plot 'theory_curve.csv' using 'fill_pct':'theta_B_deg' with lines lw 2 lc rgb '#1f77b4' title 'theory (bed surface below the axis)', \\\n"
      "     '" +
      csv_name + "' using 'fill_pct':'theta_B_deg' with points pt 7 ps 1.5 lc rgb '#d62728' title 'table fill levels'\n";
  run_gnuplot(dir, "fig3_theta_theory.png", script);
}

}  // namespace millsim
