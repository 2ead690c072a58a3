#include "report/study_report.h"

#include "report/paper_claims.h"
#include "report/resolution_plan.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "io/input_file.h"
#include "observe/flights_csv.h"
#include "report/theory_report.h"
#include "scene/shell_angle.h"
#include "scene/static_bed.h"
#include "theory/empirical_power.h"
#include "util/format.h"
#include "util/output.h"
#include "util/plot.h"
#include "util/stats.h"

namespace millsim {
namespace {

/// Flights the landing statistics rest on (those whose D is below the axis).
long landing(const Measurements& s) { return long(s.has("flights_landing") ? s.count("flights_landing") : s.count("flights")); }

std::string fmt(const char* f, double v) { return format_number(f, v, "nan"); }

/// A gnuplot script that draws the four ball-C panels of one quantity pair (ball_C.csv columns col_a, col_b),
/// a 2 x 2 grid with each panel's key outside its plot, below it.
std::string ball_c_script(const std::vector<StudyCase>& cases, const char* col_a, const char* col_b, const char* label_a, const char* label_b,
                          const char* ylabel, const char* title) {
  std::ostringstream g;
  g << gnuplot_png_terminal(1200, 950) << "set output outfile\nset datafile separator ','\n";
  const int n = int(cases.size());
  const int cols = n > 1 ? 2 : 1, rows = (n + cols - 1) / cols;
  g << "set multiplot layout " << rows << "," << cols << " title '" << title << "'\n";
  g << "set grid\nset xlabel 't (s, from the start of rotation)'\nset ylabel '" << ylabel << "'\nset xrange [0:4]\n"
    << "set key below horizontal\n";
  for (const auto& c : cases) {
    g << "set title 'fill " << fmt("%g", c.fill_pct) << " %'\n";
    g << "plot '" << c.run_dir << "/ball_C.csv' using 't_s':'" << col_a << "' with lines lw 2 title '" << label_a << "', '' using 't_s':'" << col_b
      << "' with lines lw 2 title '" << label_b << "'\n";
  }
  g << "unset multiplot\n";
  return g.str();
}

/// Table 2: the detachment point, theory against simulation (ball C's first flight and all outer flights).
void write_table2_detachment(const std::string& dir, const std::vector<StudyCase>& cases) {
  AtomicFile t(join_path(dir, "table2_detachment.csv"));
  t << "fill_pct,G_y_theory_m,G_z_theory_m,vG_y_theory_m_s,vG_z_theory_m_s,theta_G_theory_deg,ballC_G_y_m,ballC_G_z_m,"
       "ballC_vG_y_m_s,ballC_vG_z_m_s,ballC_theta_G_deg,G_y_median_m,G_z_median_m,vG_y_median_m_s,vG_z_median_m_s,"
       "theta_G_median_deg,theta_G_iqr_deg,flights\n";
  for (const auto& c : cases) {
    const auto& p = c.theory;
    const auto& s = c.summary;
    const auto& bc = c.ball_c_flight;
    const double nan = std::nan("");
    t << fmt("%g", c.fill_pct) << "," << fmt("%.4f", p.G.x()) << "," << fmt("%.4f", p.G.y()) << "," << fmt("%.4f", p.vG.x()) << ","
      << fmt("%.4f", p.vG.y()) << "," << fmt("%.2f", p.detach_theta_deg) << "," << fmt("%.4f", bc ? bc->detach_m.y() : nan) << ","
      << fmt("%.4f", bc ? bc->detach_m.z() : nan) << "," << fmt("%.4f", bc ? bc->detach_v_m_s.y() : nan) << ","
      << fmt("%.4f", bc ? bc->detach_v_m_s.z() : nan) << "," << fmt("%.2f", bc ? bc->detach_theta_deg : nan) << ","
      << fmt("%.4f", s.pair("G_median_m", 0)) << "," << fmt("%.4f", s.pair("G_median_m", 1)) << "," << fmt("%.4f", s.pair("vG_median_m_s", 0)) << ","
      << fmt("%.4f", s.pair("vG_median_m_s", 1)) << "," << fmt("%.2f", s.number("detach_theta_median_deg")) << ","
      << fmt("%.2f", s.number("detach_theta_iqr_deg")) << "," << s.count("flights") << "\n";
  }
  t.commit();
}

/// A typical dynamic angle of repose of a ball charge (Hogg & Fuerstenau). deg
constexpr double kRepose = 35.0;

/// Hogg & Fuerstenau's power of a study case (its ball load and the coal of its static bed). kW
double hogg_fuerstenau_kW(const StudyCase& c, double repose_deg) {
  const StaticBed bed = c.theory.bed;
  const double coal_kg = c.scene.coal.present ? bed.coal_bulk_m3 * (1 - c.scene.coal.bed_porosity) * c.scene.coal.density_kg_m3 : 0.0;
  return hogg_fuerstenau_power_kW(c.scene, c.scene.balls.load_kg + coal_kg, bed.area_fraction, repose_deg);
}

/// Table 3: mill power, simulation against Bond and Hogg & Fuerstenau.
void write_table3_power(const std::string& dir, const std::vector<StudyCase>& cases) {
  AtomicFile t(join_path(dir, "table3_power.csv"));
  t << "fill_pct,power_sim_kW,power_sim_W_per_m,bond_kW,hogg_fuerstenau_kW,torque_balance_rel_error,com_angle_deg\n";
  for (const auto& c : cases) {
    const double hf = hogg_fuerstenau_kW(c, kRepose);
    t << fmt("%g", c.fill_pct) << "," << fmt("%.1f", c.summary.number("power_kW_full_mill")) << "," << fmt("%.0f", c.summary.number("power_W_per_m"))
      << "," << fmt("%.1f", bond_power_kW(c.scene)) << "," << fmt("%.1f", hf) << "," << fmt("%.2e", c.summary.number("torque_balance_rel_error"))
      << "," << fmt("%.2f", c.summary.number("com_angle_deg")) << "\n";
  }
  t.commit();
}

/// Table 4: D, B and theta_B from the simulation, with their spread.
void write_table4_dem(const std::string& dir, const std::vector<StudyCase>& cases) {
  AtomicFile t(join_path(dir, "table4_dem.csv"));
  t << "fill_pct,D_y_median_m,D_z_median_m,D_y_iqr_m,D_z_iqr_m,B_y_median_m,B_z_median_m,theta_B_median_deg,theta_B_iqr_deg,"
       "theta_B_theory_deg,D_y_theory_m,D_z_theory_m,B_y_theory_m,B_z_theory_m,flights,impact_speed_median_m_s,theta_B_se_deg,"
       "D_y_se_m,D_z_se_m,B_y_se_m,B_z_se_m\n";
  for (const auto& c : cases) {
    const auto& s = c.summary;
    t << fmt("%g", c.fill_pct) << "," << fmt("%.4f", s.pair("D_median_m", 0)) << "," << fmt("%.4f", s.pair("D_median_m", 1)) << ","
      << fmt("%.4f", s.pair("D_iqr_m", 0)) << "," << fmt("%.4f", s.pair("D_iqr_m", 1)) << "," << fmt("%.4f", s.pair("B_median_m", 0)) << ","
      << fmt("%.4f", s.pair("B_median_m", 1)) << "," << theta_text(s.number("theta_B_median_deg"), 2) << ","
      << fmt("%.2f", s.number("theta_B_iqr_deg")) << "," << theta_text(c.theory.theta_deg, 2) << "," << fmt("%.4f", c.theory.D.x())
      << "," << fmt("%.4f", c.theory.D.y()) << "," << fmt("%.4f", c.theory.B.x()) << "," << fmt("%.4f", c.theory.B.y()) << "," << landing(s) << ","
      << fmt("%.3f", s.number("impact_speed_median_m_s")) << "," << fmt("%.2f", s.se("theta_B_median_deg"));
    // Standard errors of the medians: D's from its IQR and the landing flights; B's from theta_B's (B lies
    // on the shell at theta_B: B_y = -R sin theta, B_z = -R cos theta).
    const double n = double(landing(s)), R = c.scene.mill.radius_m, th = s.number("theta_B_median_deg") * M_PI / 180;
    const double se_th = s.se("theta_B_median_deg") * M_PI / 180;
    t << "," << fmt("%.4f", median_se(s.pair("D_iqr_m", 0), n)) << "," << fmt("%.4f", median_se(s.pair("D_iqr_m", 1), n)) << ","
      << fmt("%.4f", R * std::abs(std::cos(th)) * se_th) << "," << fmt("%.4f", R * std::abs(std::sin(th)) * se_th) << "\n";
  }
  t.commit();
}

/// Fewest landing flights a fill level's theta_B is drawn from before the figures mark it as resting on few.
constexpr long kFewLandings = 30;

/// Figs. 6-11 (gnuplot, when present). Returns whether any run has landing flights (Figs. 8-11 need them).
/// Columns by name (table4_dem.csv, ball_C.csv); keys below the plots, off the data; the fill axis ends at the
/// data; the angle axes read as the tables print (theta in [0, 360), gnuplot_theta_axis); a point resting on
/// fewer than kFewLandings landing flights is ringed and named in the key.
bool write_study_figures(const std::string& dir, const std::vector<StudyCase>& cases) {
  std::vector<double> fills;
  for (const auto& c : cases) fills.push_back(c.fill_pct);
  const std::string head = gnuplot_png_terminal() + "set output outfile\nset datafile separator ','\nset grid\nset key below\n" +
                           gnuplot_x_range(fills, 0.8) + "set xlabel 'fill level (%, Eq. 1)'\n";
  run_gnuplot(dir, "fig6_ballC_position.png", ball_c_script(cases, "y_m", "z_m", "y", "z", "position (m)", "Ball C: position (Fig. 6)"));
  run_gnuplot(dir, "fig7_ballC_velocity.png", ball_c_script(cases, "vy_m_s", "vz_m_s", "v_y", "v_z", "velocity (m/s)", "Ball C: velocity (Fig. 7)"));
  // Figs. 8-11 need at least one run with landing flights (a run too short for any has none).
  bool have_landings = false, few = false;
  std::vector<double> theta_span;  // what the angle axes must show, on the branch [90, 450): medians +- IQR/2, theory
  for (const auto& c : cases) {
    const double th = study_number(c, "theta_B_median_deg"), iqr = c.summary.number("theta_B_iqr_deg");
    have_landings = have_landings || std::isfinite(th);
    few = few || (std::isfinite(th) && landing(c.summary) < kFewLandings);
    theta_span.insert(theta_span.end(), {th - iqr / 2, th + iqr / 2, shell_theta_unwrapped_deg(c.theory.theta_deg)});
  }
  // A column's value as the figure plots it, a gnuplot expression: an angle taken to the branch by u()
  // (gnuplot_theta_axis), others as stored; col() the same as a using-column.
  const auto value = [](const char* name, bool angle) {
    return angle ? std::string("u(column('") + name + "'))" : std::string("column('") + name + "')";
  };
  const auto col = [&](const char* name, bool angle) { return angle ? "(" + value(name, angle) + ")" : "'" + std::string(name) + "'"; };
  // An IQR bar: the median +- half the IQR of table4_dem.csv's columns.
  const auto iqr_bars = [&](const char* median, const char* iqr, bool angle) {
    const std::string m = value(median, angle);
    return "'fill_pct':" + col(median, angle) + ":(" + m + "-column('" + iqr + "')/2):(" + m + "+column('" + iqr + "')/2)";
  };
  // A standard-error bar, drawn 0.25 % to the right of the IQR bar so that both show: the sampling error of
  // the median, from which a reader judges a trend (the IQR is the spread of single flights).
  const auto se_bars = [&](const char* median, const char* se, const char* title, bool angle) {
    return ", '' using (column('fill_pct')+0.25):" + col(median, angle) + ":'" + se + "' with yerrorbars lw 2 pt 1 lc rgb 'black' title '" + title + "'";
  };
  // The ring round a point drawn from few landing flights (table4_dem.csv's flights column).
  const auto few_ring = [&](const char* median, bool angle) {
    if (!few) return std::string();
    return ", '' using 'fill_pct':(column('flights') < " + std::to_string(kFewLandings) + " ? " + value(median, angle) +
           " : 1/0) with points pt 6 ps 3 lw 2 lc rgb '#d62728' title 'from fewer than " + std::to_string(kFewLandings) + " landing flights'";
  };
  const std::string theta_axis = gnuplot_theta_axis(theta_span);
  if (have_landings) {
    run_gnuplot(dir, "fig8_theta_sim.png",
                head + theta_axis +
                    "set title 'Simulation: angular position θ_B of the maximum-vibration point (median; IQR and standard-error bars)'\n"
                    "set ylabel 'θ_B (°, from C in the rotation direction)'\n"
                    "plot 'table4_dem.csv' using " +
                    iqr_bars("theta_B_median_deg", "theta_B_iqr_deg", true) + " with yerrorlines lw 2 pt 7 lc rgb '#1f77b4' title 'simulation (median, IQR)'" +
                    se_bars("theta_B_median_deg", "theta_B_se_deg", "standard error of the median", true) + few_ring("theta_B_median_deg", true) + "\n");
    // Figs. 9 and 10: y in blue, z in red; theory dashed and hollow, simulation solid and filled (no pale colours on white).
    run_gnuplot(dir, "fig9_D_compare.png",
                head +
                    "set title 'Collision point D: theory and simulation (Fig. 9)'\nset ylabel 'coordinate (m)'\n"
                    "set offsets 0,0,0.1,0.1\nplot 'table4_dem.csv' using 'fill_pct':'D_y_theory_m' with linespoints lw 2 dt 2 pt 6 lc rgb '#1f77b4' title 'D_y theory', "
                    "'' using " +
                    iqr_bars("D_y_median_m", "D_y_iqr_m", false) + " with yerrorlines lw 2 pt 7 lc rgb '#1f77b4' title 'D_y simulation (median, IQR)'" +
                    se_bars("D_y_median_m", "D_y_se_m", "D_y standard error", false) +
                    ", '' using 'fill_pct':'D_z_theory_m' with linespoints lw 2 dt 2 pt 4 lc rgb '#d62728' title 'D_z theory', '' using " +
                    iqr_bars("D_z_median_m", "D_z_iqr_m", false) + " with yerrorlines lw 2 pt 5 lc rgb '#d62728' title 'D_z simulation (median, IQR)'" +
                    se_bars("D_z_median_m", "D_z_se_m", "D_z standard error", false) + few_ring("D_y_median_m", false) + "\n");
    run_gnuplot(dir, "fig10_B_compare.png",
                head +
                    "set title 'Maximum-vibration point B: theory and simulation (Fig. 10)'\nset ylabel 'coordinate (m)'\n"
                    "set offsets 0,0,0.1,0.1\nplot 'table4_dem.csv' using 'fill_pct':'B_y_theory_m' with linespoints lw 2 dt 2 pt 6 lc rgb '#1f77b4' title 'B_y theory', "
                    "'' using 'fill_pct':'B_y_median_m' with linespoints lw 2 pt 7 lc rgb '#1f77b4' title 'B_y simulation (median)'" +
                    se_bars("B_y_median_m", "B_y_se_m", "B_y standard error", false) +
                    ", '' using 'fill_pct':'B_z_theory_m' with linespoints lw 2 dt 2 pt 4 lc rgb '#d62728' title 'B_z theory', "
                    "'' using 'fill_pct':'B_z_median_m' with linespoints lw 2 pt 5 lc rgb '#d62728' title 'B_z simulation (median)'" +
                    se_bars("B_z_median_m", "B_z_se_m", "B_z standard error", false) + few_ring("B_y_median_m", false) + "\n");
    run_gnuplot(dir, "fig11_theta_compare.png",
                head + theta_axis +
                    "set title 'θ_B of the maximum-vibration point B: theory and simulation (Fig. 11)'\n"
                    "set ylabel 'θ_B (°, from C in the rotation direction)'\n"
                    "plot 'table4_dem.csv' using 'fill_pct':" + col("theta_B_theory_deg", true) +
                    " with linespoints lw 2 pt 6 lc rgb 'black' title 'theory (exact cos α)', '' using " +
                    iqr_bars("theta_B_median_deg", "theta_B_iqr_deg", true) + " with yerrorlines lw 2 pt 7 lc rgb '#1f77b4' title 'simulation (median, IQR)'" +
                    se_bars("theta_B_median_deg", "theta_B_se_deg", "standard error of the median", true) + few_ring("theta_B_median_deg", true) + "\n");
  } else {
    std::cerr << "millsim study: Figs. 8-11 not drawn: no run has a flight that landed below the axis (runs too short?)\n";
  }

  return have_landings;
}

/// Table 5 and Fig. 13: the three angles of the maximum-vibration point against fill, beside the theory's:
/// the tracker's theta_B, the shell impact-energy map's peak and the elastic shell's vibration peak (its
/// accelerometers' band RMS by angle, docs/vibration.md). Only when some run simulated the shell
/// (outputs.vibration). Returns whether table5_vibration.csv was written.
bool write_vibration_outputs(const std::string& dir, const std::vector<StudyCase>& cases) {
  bool any = false;
  for (const auto& c : cases) any = any || std::isfinite(c.summary.number("theta_peak_vibration_deg"));
  if (!any) return false;
  AtomicFile t(join_path(dir, "table5_vibration.csv"));
  t << "fill_pct,theta_theory_deg,theta_B_median_deg,theta_B_se_deg,theta_peak_shell_deg,theta_peak_shell_se_deg,theta_peak_vibration_deg,"
       "theta_peak_vibration_se_deg,theta_peak_vibration_width_deg,theta_peak_vibration_width_se_deg,theta_peak_width_deg,"
       "theta_peak_width_se_deg,vibration_band_rms_m_s2,theta_peak_vibration4_deg,theta_peak_vibration4_se_deg,theta_peak_vibration4_width_deg,"
       "theta_peak_vibration4_width_se_deg\n";
  for (const auto& c : cases) {
    const auto& s = c.summary;
    t << fmt("%g", c.fill_pct) << "," << theta_text(c.theory.theta_deg, 2);
    for (const char* k : {"theta_B_median_deg", "theta_peak_shell_deg", "theta_peak_vibration_deg"}) t << "," << theta_text(s.number(k), 2) << "," << fmt("%.2f", s.se(k));
    // The two maps' widths with their jackknife errors: the vibration peak against the impact peak it is compared with.
    for (const char* k : {"theta_peak_vibration_width_deg", "theta_peak_vibration_width_se_deg", "theta_peak_width_deg", "theta_peak_width_se_deg"})
      t << "," << fmt("%.1f", s.number(k));
    t << "," << fmt("%.4g", s.number("vibration_band_rms_m_s2"));
    // The fourth-moment map's peak (docs/vibration.md, "The peak's width"), after the columns of earlier tables.
    t << "," << theta_text(s.number("theta_peak_vibration4_deg"), 2) << "," << fmt("%.2f", s.se("theta_peak_vibration4_deg"));
    for (const char* k : {"theta_peak_vibration4_width_deg", "theta_peak_vibration4_width_se_deg"}) t << "," << fmt("%.1f", s.number(k));
    t << "\n";
  }
  t.commit();
  if (!gnuplot_available()) return true;
  std::vector<double> fills, span;  // the angle axis: every angle drawn, on the branch [90, 450), with its error
  for (const auto& c : cases) {
    fills.push_back(c.fill_pct);
    span.push_back(shell_theta_unwrapped_deg(c.theory.theta_deg));
    for (const char* k : {"theta_B_median_deg", "theta_peak_shell_deg", "theta_peak_vibration_deg"})
      span.insert(span.end(), {study_number(c, k) - c.summary.se(k), study_number(c, k) + c.summary.se(k)});
  }
  std::ostringstream g;
  g << gnuplot_png_terminal() << "set output outfile\nset datafile separator ','\nset grid\nset key below\n" << gnuplot_x_range(fills, 0.8)
    << gnuplot_theta_axis(span) << "set xlabel 'fill level (%, Eq. 1)'\n"
    << "set title 'The maximum-vibration point: theory, theta_B, shell impacts and the shell vibration (Fig. 13)'\n"
    << "set ylabel 'θ (°, from C in the rotation direction)'\n"
    << "plot 'table5_vibration.csv' using 'fill_pct':(u(column('theta_theory_deg'))) with linespoints lw 2 pt 6 lc rgb 'black' title 'theory', "
    << "'' using 'fill_pct':(u(column('theta_B_median_deg'))):'theta_B_se_deg' with yerrorlines lw 2 pt 7 lc rgb '#2ca02c' title 'θ_B (median ± se)', "
    << "'' using 'fill_pct':(u(column('theta_peak_shell_deg'))):'theta_peak_shell_se_deg' with yerrorlines lw 2 pt 5 lc rgb '#ff7f0e' title "
       "'shell-impact peak (± se)', "
    << "'' using 'fill_pct':(u(column('theta_peak_vibration_deg'))):'theta_peak_vibration_se_deg' with yerrorlines lw 2 pt 9 lc rgb '#d62728' title "
       "'shell-vibration peak (± se)'\n";
  run_gnuplot(dir, "fig13_vibration.png", g.str());
  return true;
}

/// Fig. 12: the collision spectra of the fill levels, one panel per pair type with a curve per fill level
/// (impacts per second of the slice per bin, against the normal impact energy). Panels only for pair types
/// that some run has impacts of. Returns whether it was drawn (runs without collision_spectrum.csv: not).
bool write_fig12_spectra(const std::string& dir, const std::vector<StudyCase>& cases) {
  std::vector<const StudyCase*> with;
  for (const auto& c : cases)
    if (is_input_file(join_path(dir, c.run_dir + "/collision_spectrum.csv"))) with.push_back(&c);
  if (with.empty() || !gnuplot_available()) return false;
  std::vector<std::string> types;
  for (int t = 0; t < kPairTypeCount; ++t) {
    const std::string name = pair_type_name(static_cast<PairType>(t));
    bool any = false;
    for (const StudyCase* c : with)
      if (c->summary.has("collision_impacts_by_pair")) {
        const auto counts = c->summary.counts("collision_impacts_by_pair");
        const auto it = counts.find(name);
        any = any || (it != counts.end() && it->second > 0);
      }
    if (any) types.push_back(name);
  }
  if (types.empty()) return false;
  const int cols = types.size() > 4 ? 3 : 2, rows = int((types.size() + size_t(cols) - 1) / size_t(cols));
  std::ostringstream g;
  g << gnuplot_png_terminal(500 * cols, 400 * rows) << "set output outfile\nset termoption noenhanced\nset datafile separator ','\nset grid\n"
    << "set logscale xy\nset format x '1e%L'\nset format y '1e%L'\nset key below horizontal\n"
    << "set multiplot layout " << rows << "," << cols
    << " title 'Collision spectra (Fig. 12): impacts per s of the slice per bin (10 per decade) against 1/2 m* v_n^2'\n"
    << "set xlabel 'normal impact energy (J)'\nset ylabel 'impacts per s per bin'\n";
  for (const auto& t : types) {
    g << "set title '" << t << "'\nplot ";
    for (size_t k = 0; k < with.size(); ++k)
      g << (k ? ", " : "") << "'" << with[k]->run_dir << "/collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq '" << t
        << "' && $5 > 0 ? $5 : 1/0) with linespoints lw 2 pt 7 ps 0.5 title 'fill " << fmt("%g", with[k]->fill_pct) << " %'";
    g << "\n";
  }
  g << "unset multiplot\n";
  run_gnuplot(dir, "fig12_collision_spectra.png", g.str());
  return true;
}

/// "falls", "rises" or "no trend resolved", judged at two standard errors of a fitted slope, lack of fit
/// included (LinearFit::slope_se).
const char* trend_at_2se(const LinearFit& f) {
  const double sl = f.b, se = f.slope_se();
  return sl + 2 * se < 0 ? "falls" : sl - 2 * se > 0 ? "rises" : "no trend resolved";
}

/// The batch-means check of theta_B's errors: per fill level the median with its IQR error beside the
/// block medians and their mean with its batch-means error.
std::string block_table_markdown(const std::vector<StudyCase>& cases) {
  std::ostringstream md;
  md << "\n### The errors, checked by batch means\n\nThe standard errors above treat the landing flights as independent draws from one "
        "distribution. Split into "
     << kStudyBlocks << " equal blocks of detachment time, a steady charge gives block medians that scatter as those errors say; a charge "
                        "that drifts over the window scatters more, and the batch-means error (the spread of the block medians / sqrt("
     << kStudyBlocks << ")) is the one to trust.\n\n| fill % | median (IQR error) deg | block medians deg | block mean ± batch-means error deg |\n|---|---|---|---|\n";
  for (const auto& c : cases) {
    const BlockMedian& b = c.theta_b_blocks;
    std::string meds;
    for (size_t k = 0; k < b.medians.size(); ++k)
      meds += (k ? ", " : "") + theta_text(b.medians[k]) + " (" + std::to_string(b.counts[k]) + ")";
    md << "| " << fmt("%g", c.fill_pct) << " | " << theta_text(c.summary.number("theta_B_median_deg")) << " ± " << fmt("%.1f", c.summary.se("theta_B_median_deg"))
       << " | " << (meds.empty() ? "-" : meds) << " | " << (b.ok ? theta_text(b.mean) + " ± " + fmt("%.1f", b.se) : std::string("not enough landings per block"))
       << " |\n";
  }
  const LinearFit fb = theta_b_block_fit(cases);
  if (!fb.ok)
    md << "\nNo slope with these errors: a run has fewer than " << kMinPerBlock << " landing flights in some block.\n";
  else
    md << "\nWith these errors the weighted slope of theta_B against fill is " << slope_with_errors(fb)
       << " deg per % (block counts of landing flights in brackets).\n";
  return md.str();
}

/// "0.22 ± 0.01" (a fraction), "331.5 ± 0.4" (an angle, printed in [0, 360)), "-" for none.
std::string class_cell(const LandingClassStats& c) {
  if (c.count == 0) return fmt("%.2f", c.fraction) + "; -";
  return fmt("%.2f", c.fraction) + " ± " + fmt("%.2f", c.fraction_se) + "; " + theta_text(c.median_deg) + " ± " + fmt("%.1f", c.median_se_deg) + "; " +
         theta_text(c.mode_deg);
}

/// B decomposed: each fill level's landings by class, the detachment distribution, and the outer-ball layer
/// beside the shell layer where the runs tracked it.
std::string landing_classes_markdown(const std::vector<StudyCase>& cases) {
  std::ostringstream md;
  md << "\n## Where the tracked balls land: B by landing class\n\n"
     << "theta_B over all landing flights is a mixture whose weights can move with the fill level while no part of it moves: the toe "
        "side (B before C, 90-360 deg), past C (within 30 deg past the bottom point) and the rising side (30-90 deg up it). The paper's B "
        "is the toe-side one: its construction lands the outermost ball's parabola on the charge surface before the toe, beside the falling "
        "shell (its B, (0.83, -1.54) m, is at 331.7 deg); a ball thrown past C strikes the bed that rises with the shell, not the shell point "
        "the paper's sensor watches. Each cell: fraction of the landing flights ± its binomial error; median ± its IQR error; mode "
        "(peak of a kernel density, 2 deg bandwidth), deg.\n\n"
     << "| fill % | landings | all: median deg | toe side | past C | rising side | detachment median (quartiles) deg |\n|---|---|---|---|---|---|---|\n";
  for (const auto& c : cases) {
    const LandingSplit& L = c.landings;
    md << "| " << fmt("%g", c.fill_pct) << " | " << L.landings << " | " << theta_text(c.summary.number("theta_B_median_deg")) << " | "
       << class_cell(L.classes[size_t(LandingClass::Toe)]) << " | " << class_cell(L.classes[size_t(LandingClass::PastC)]) << " | "
       << class_cell(L.classes[size_t(LandingClass::Rising)]) << " | " << theta_text(L.detach_median_deg) << " (" << theta_text(L.detach_q1_deg) << "-"
       << theta_text(L.detach_q3_deg) << ") |\n";
  }
  const LinearFit toe = theta_b_toe_fit(cases), all = theta_b_fit(cases);
  if (cases.size() >= 2 && toe.ok && all.ok)
    md << "\nSlopes against fill, deg per %: all landings " << slope_with_errors(all) << "; toe side " << slope_with_errors(toe)
       << ". Errors first with lack of fit (the covariance scaled by chi2/dof when the points scatter about the line more than their errors "
          "allow); a trend is called resolved on that one.\n";
  bool outer = false;
  for (const auto& c : cases) outer = outer || c.summary.has("outer_flights");
  if (!outer) return md.str();
  md << "\nThe outer-ball layer (`outputs.tracker_outer_layer`: a ball with no other ball outboard of it, so one carried on coal layers "
        "counts) beside the shell layer (within one ball diameter of the shell), docs/tracker.md:\n\n"
     << "| fill % | shell layer: flights (landing) | its theta_B median; toe-side median deg | outer-ball layer: flights (landing) | its theta_B "
        "median; toe-side median deg | its detachment median (quartiles) deg |\n|---|---|---|---|---|---|\n";
  for (const auto& c : cases) {
    const Measurements& s = c.summary;
    const LandingClassStats& t = c.landings.classes[size_t(LandingClass::Toe)];
    md << "| " << fmt("%g", c.fill_pct) << " | " << s.count("flights") << " (" << landing(s) << ") | " << theta_text(s.number("theta_B_median_deg")) << " ± "
       << fmt("%.1f", s.se("theta_B_median_deg")) << "; " << theta_text(t.count ? t.median_deg : NAN) << " | ";
    if (!s.has("outer_flights")) {
      md << "- | - | - |\n";
      continue;
    }
    md << s.count("outer_flights") << " (" << s.count("outer_flights_landing") << ") | " << theta_text(s.number("outer_theta_B_median_deg")) << " ± "
       << fmt("%.1f", s.se("outer_theta_B_median_deg")) << "; " << theta_text(s.number("outer_theta_B_toe_median_deg")) << " | "
       << theta_text(s.number("outer_detach_theta_median_deg")) << " (" << theta_text(s.number("outer_detach_theta_q1_deg")) << "-"
       << theta_text(s.number("outer_detach_theta_q3_deg")) << ") |\n";
  }
  return md.str();
}

/// The verdicts on the paper's findings: theta against fill in theory and simulation, its fitted slope, and
/// the simulated theta against the theory.
std::vector<std::string> study_verdicts(const std::vector<StudyCase>& cases) {
  std::vector<std::string> verdicts;
  bool theory_falls = true, sim_falls = true, below = true;
  for (size_t i = 1; i < cases.size(); ++i) {
    theory_falls = theory_falls && cases[i].theory.theta_deg < cases[i - 1].theory.theta_deg;  // (one fill level: no trend, below)
    sim_falls = sim_falls && study_number(cases[i], "theta_B_median_deg") < study_number(cases[i - 1], "theta_B_median_deg");
  }
  std::ostringstream per_fill;
  bool unmeasured = false;  // a fill level without a theta_B (no landing): no verdict on it, never "does NOT hold"
  for (const auto& c : cases) {
    const double sim = study_number(c, "theta_B_median_deg");
    const bool b = sim < shell_theta_unwrapped_deg(c.theory.theta_deg);
    unmeasured = unmeasured || !std::isfinite(sim);
    below = below && (b || !std::isfinite(sim));
    per_fill << (per_fill.tellp() > 0 ? "; " : "") << fmt("%g", c.fill_pct) << " %: "
             << (std::isfinite(sim) ? theta_text(sim) + " vs " + theta_text(c.theory.theta_deg) + " deg" + (b ? "" : " (not below)")
                                    : std::string("no theta_B (no landing)"));
  }
  const char* const one = "not judged (one fill level)";
  verdicts.push_back(std::string("Theory: theta falls as the fill level rises: ") + (cases.size() < 2 ? one : theory_falls ? "holds" : "does NOT hold") + ".");
  verdicts.push_back(std::string("Simulation: the median theta_B falls as the fill level rises: ") +
                     (cases.size() < 2 ? one : unmeasured ? "not judged (a fill level has no theta_B)" : sim_falls ? "holds" : "does NOT hold") + ".");
  {
    // The trend with its error: weighted least-squares slope of theta_B against fill (weights 1/se^2),
    // beside the theory's slope over the same fills. The slope's error includes lack of fit (scaled by
    // sqrt(chi2/dof) when the points scatter about the line more than their errors allow) and is the one
    // the verdict uses; the error from the points' own errors alone is stated beside it.
    const LinearFit fit = theta_b_fit(cases);
    if (cases.size() >= 2 && fit.ok) {
      const double slope = fit.b, slope_se = fit.slope_se();
      const double t_slope = theory_theta_slope(cases);
      verdicts.push_back("Simulation: theta_B against fill (all landings), weighted linear fit: " + slope_with_errors(fit) +
                         " deg per % fill (theory " + fmt("%.2f", t_slope) + "); " +
                         (slope + 2 * slope_se < 0   ? "a fall resolved beyond 2 standard errors"
                          : slope - 2 * slope_se > 0 ? "a rise resolved beyond 2 standard errors: the paper's fall does NOT hold"
                                                     : "not resolved at 2 standard errors with lack of fit") +
                         ".");
    }
    const LinearFit toe = theta_b_toe_fit(cases);
    if (cases.size() >= 2 && toe.ok)
      verdicts.push_back("Simulation: the toe-side theta_B (landings before C: the paper's B) against fill: " + slope_with_errors(toe) +
                         " deg per % fill (" + trend_at_2se(toe) + " at 2 standard errors with lack of fit).");
  }
  {
    // The same slope with batch-means errors: they hold when the charge drifts over the window, which the
    // IQR errors (independent flights from one distribution) do not allow for.
    const LinearFit fb = theta_b_block_fit(cases);
    if (cases.size() >= 2 && fb.ok) {
      verdicts.push_back("Simulation: theta_B against fill with batch-means errors (" + std::to_string(kStudyBlocks) +
                         " time blocks per run, for a charge that drifts): " + slope_with_errors(fb) + " deg per % fill (" + trend_at_2se(fb) +
                         " at 2 standard errors with lack of fit).");
    } else if (cases.size() >= 2) {
      std::string short_of;
      for (const auto& c : cases)
        if (!c.theta_b_blocks.ok) short_of += (short_of.empty() ? "" : ", ") + fmt("%g", c.fill_pct) + " %";
      verdicts.push_back("Simulation: theta_B's errors not checked by batch means: too few landing flights in some time block at " + short_of +
                         " (the landings are not spread over the window; see report.md).");
    }
  }
  // The other slopes the resolved study quotes: the shell-impact peak (outputs.shell_impacts), the elastic
  // shell's vibration peak (the paper's measurand, outputs.vibration; a run without it has no point) and the power.
  for (const auto& [key, what, unit] : {std::tuple<const char*, const char*, const char*>{"theta_peak_shell_deg", "the shell-impact peak", "deg"},
                                        {"theta_peak_vibration_deg", "the shell-vibration peak (elastic shell, band RMS)", "deg"},
                                        {"power_kW_full_mill", "the full-mill power", "kW"}}) {
    const LinearFit f = fill_fit(cases, key);
    if (cases.size() < 2 || !f.ok) continue;
    verdicts.push_back(std::string("Simulation: ") + what + " against fill, weighted linear fit: " + slope_with_errors(f) + " " + unit +
                       " per % fill (" + trend_at_2se(f) + " at 2 standard errors with lack of fit).");
  }
  verdicts.push_back(std::string("Simulation: theta_B lies below the theory at every fill level: ") +
                     (!below ? "does NOT hold" : unmeasured ? "not judged" : "holds") + " (" + per_fill.str() + ")");

  return verdicts;
}

/// The head of report.md when runs did not finish: which, and that nothing below uses them.
std::string excluded_markdown(const StudySettings& st) {
  if (st.excluded.empty()) return "";
  std::ostringstream md;
  md << "**Incomplete study: " << st.excluded.size() << (st.excluded.size() == 1 ? " run" : " runs")
     << " did not finish and " << (st.excluded.size() == 1 ? "is" : "are") << " left out of every table, fit, figure and verdict below:**\n\n";
  for (const auto& e : st.excluded) md << "- " << e << "\n";
  md << "\n";
  return md.str();
}

/// report.md: the findings, the settings, one row per fill level, the tables and the figures.
void write_study_markdown(const std::string& dir, const std::vector<StudyCase>& cases, const StudySettings& st,
                          const std::vector<std::string>& verdicts, bool have_landings) {
  const Scene& base = cases.front().scene;
  const double R = base.mill.radius_m;
  std::ostringstream md;
  md << "# millsim study: the fill level and the maximum-vibration point\n\n"
     << excluded_markdown(st)
     << "Reproduction of Huang, Jia & Zhong (2010), *New Method to Measure the Fill Level of the Ball Mill I*. "
     << "theta is measured on the shell from the bottom point C in the direction of the shell's rotation and printed in [0, 360) "
        "everywhere (1.4 is 1.4 deg past C, beside 342.6 before it); the fits take the angles on one continuous branch (docs/frame.md).\n\n"
     << "## Findings\n\n";
  for (const auto& v : verdicts) md << "- " << v << "\n";
  md << "\n## Settings\n\n"
     << "- engine: " << st.engine << " (" << cases.front().summary.text("precision") << "), fidelity: " << st.fidelity << "\n"
     << "- mill: R = " << R << " m, L = " << base.mill.length_m << " m, " << fmt("%.3f", base.mill.speed_rad_s) << " rad/s ("
     << fmt("%.1f", 100 * base.speed_fraction_critical()) << " % of critical), " << base.mill.liner.lifters << " lifters of "
     << base.mill.liner.lifter_height_m << " m x " << base.mill.liner.lifter_width_m << " m\n"
     << "- slice " << base.run.slice_length_m << " m; settle " << base.run.settle_s << " s, spin-up " << base.run.spinup_s << " s, rotation "
     << base.run.duration_s << " s, statistics from t = " << base.run.startup_s << " s ("
     << fmt("%.1f", (base.run.duration_s - base.run.startup_s) * base.mill.speed_rad_s / (2 * M_PI)) << " revolutions)\n"
     << "- coal radius " << (cases.back().scene.coal.present ? cases.back().scene.coal.radius_m : 0.0) << " m (the paper: 0.01 m); overrides:";
  for (const auto& o : st.overrides) md << " `" << o << "`";
  if (st.wall_s > 0 && st.kept + st.resumed > 0)
    md << "\n- this invocation " << fmt("%.0f", st.wall_s) << " s with " << st.jobs << " runs in parallel; " << st.kept
       << " run(s) kept from an earlier invocation, " << st.resumed
       << " resumed from a checkpoint: the wall times below are each run's own, all its parts\n\n";
  else if (st.wall_s > 0)
    md << "\n- study wall time " << fmt("%.0f", st.wall_s) << " s with " << st.jobs << " runs in parallel\n\n";
  else
    md << "\n- report rewritten from stored runs (`--report-only`); the wall times below are each run's own\n\n";
  md << "| fill % | balls | coal | dt s | wall s | flights (landing below the axis) | theta_B median deg (IQR; standard error) | theory deg | power "
        "kW | Bond kW |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : cases) {
    const auto& s = c.summary;
    md << "| " << fmt("%g", c.fill_pct) << " | " << s.count("balls") << " | " << s.count("coal") << " | " << fmt("%.3g", s.number("dt_s")) << " | "
       << fmt("%.0f", c.wall_s) << " | " << s.count("flights") << " (" << landing(s) << ") | " << theta_text(s.number("theta_B_median_deg")) << " ("
       << fmt("%.1f", s.number("theta_B_iqr_deg")) << "; " << fmt("%.1f", s.se("theta_B_median_deg")) << ") | " << theta_text(c.theory.theta_deg)
       << " | " << fmt("%.0f", s.number("power_kW_full_mill")) << " | " << bond_power_cell(c.scene, "%.0f") << " |\n";
  }
  std::set<std::string> no_bond;  // why a Bond cell says none, once per reason
  for (const auto& c : cases)
    if (const std::string why = bond_power_out_of_range(c.scene); !why.empty() && no_bond.insert(why).second) md << "\nBond kW none: " << why << ".\n";
  md << "\n## What the paper says, point by point\n\n" << paper_claims_markdown(paper_claims(cases));
  md << "\n## What resolving the trend takes\n\n" << resolution_plan_markdown(plan_resolution(cases), st.jobs);
  md << block_table_markdown(cases);
  md << landing_classes_markdown(cases);
  md << "\n## Tables\n\n"
     << "`table1_theory.csv` (theory, exact cos alpha), `table2_detachment.csv` (detachment point G and its velocity: theory, "
     << "ball C's first flight after start-up, median of all outermost-ball flights), `table3_power.csv` (power: simulation, Bond, "
     << "Hogg & Fuerstenau), `table4_dem.csv` (D, B, theta_B: simulation medians and IQR beside the theory). In `table3_power.csv`, "
     << "Bond is F. C. Bond (1961) in the Rowland & Kjos form and Hogg & Fuerstenau (1972) the torque-arm model with a dynamic angle of "
     << "repose of " << fmt("%g", kRepose) << " deg, both for the full mill of " << base.mill.length_m << " m. The columns of every table: "
     << "docs/outputs.md.\n\n"
     << "## Figures\n\n"
     << "![Fig. 3](fig3_theta_theory.png)\n\n![Fig. 6](fig6_ballC_position.png)\n\n![Fig. 7](fig7_ballC_velocity.png)\n\n"
     << (have_landings ? "![Fig. 8](fig8_theta_sim.png)\n\n![Fig. 9](fig9_D_compare.png)\n\n![Fig. 10](fig10_B_compare.png)\n\n"
                         "![Fig. 11](fig11_theta_compare.png)\n"
                       : "Figs. 8-11 not drawn: no run has a flight that landed below the axis (runs too short?).\n");
  if (is_input_file(join_path(dir, "fig5_charge_motion.png"))) md << "\n![Fig. 5](fig5_charge_motion.png)\n";
  if (is_input_file(join_path(dir, "table5_vibration.csv")))
    md << "\n`table5_vibration.csv`: the three angles of the maximum-vibration point with their standard errors: theta_B, the "
          "shell-impact peak and the elastic shell's vibration peak (docs/vibration.md), beside the theory.\n";
  if (is_input_file(join_path(dir, "fig13_vibration.png"))) md << "\n![Fig. 13](fig13_vibration.png)\n";
  if (is_input_file(join_path(dir, "fig12_collision_spectra.png")))
    md << "\n![Fig. 12](fig12_collision_spectra.png)\n\nFig. 12: collision spectra (docs/collision_spectrum.md): the impacts per second of each "
          "pair type and fill level, binned by normal impact energy; each run's `collision_spectrum.csv` holds the numbers and its "
          "summary.json the dissipated power (`dissipation_W`).\n";
  write_file_atomic(join_path(dir, "report.md"), md.str());
}

}  // namespace

std::optional<Flight> first_flight(const std::vector<FlightRow>& rows, int ball, double t_from) {
  for (const FlightRow& r : rows)
    if (r.flight.particle == ball && r.flight.t_detach_s >= t_from) return r.flight;
  return std::nullopt;
}

std::optional<Flight> read_first_flight(const std::string& path, int ball, double t_from) {
  if (!is_input_file(path)) return std::nullopt;
  return first_flight(read_flights_csv(path), ball, t_from);
}

double study_number(const StudyCase& c, const std::string& key) {
  const double v = c.summary.number(key);
  return key.starts_with("theta_") && key.ends_with("_deg") ? shell_theta_unwrapped_deg(v) : v;
}

LinearFit fill_fit(const std::vector<StudyCase>& cases, const std::string& key) {
  std::vector<double> x, y, se;
  for (const auto& c : cases) {
    x.push_back(c.fill_pct);
    y.push_back(study_number(c, key));
    se.push_back(c.summary.se(key));
  }
  return weighted_line_fit(x, y, se);
}

LinearFit theta_b_fit(const std::vector<StudyCase>& cases) { return fill_fit(cases, "theta_B_median_deg"); }

LinearFit theta_b_toe_fit(const std::vector<StudyCase>& cases) {
  std::vector<double> x, y, se;
  for (const auto& c : cases) {
    const LandingClassStats& t = c.landings.classes[size_t(LandingClass::Toe)];
    if (t.count == 0) return {};
    x.push_back(c.fill_pct), y.push_back(t.median_deg), se.push_back(t.median_se_deg);
  }
  return weighted_line_fit(x, y, se);
}

std::string slope_with_errors(const LinearFit& f, int digits) {
  const std::string d = "%." + std::to_string(digits) + "f";
  std::string out = fmt(d.c_str(), f.b) + " +- " + fmt(d.c_str(), f.slope_se());
  if (f.n > 2)
    out += " (+- " + fmt(d.c_str(), f.slope_se_unscaled()) + " from the points' own errors alone; chi2/dof " + fmt("%.1f", f.chi2_per_dof()) + ")";
  else
    out += " (two points: lack of fit not judged)";
  return out;
}

LinearFit theta_b_block_fit(const std::vector<StudyCase>& cases) {
  std::vector<double> x, y, se;
  for (const auto& c : cases) {
    if (!c.theta_b_blocks.ok) return {};  // a slope over the fills that happen to have landings would mislead
    x.push_back(c.fill_pct), y.push_back(c.theta_b_blocks.mean), se.push_back(c.theta_b_blocks.se);
  }
  return weighted_line_fit(x, y, se);
}

double theory_theta_slope(const std::vector<StudyCase>& cases) {
  if (cases.size() < 2) return NAN;
  std::vector<double> x, th;
  for (const auto& c : cases) x.push_back(c.fill_pct), th.push_back(c.theory.theta_deg);
  return line_slope(x, th);
}

std::vector<std::string> write_study_report(const std::string& dir, std::vector<StudyCase>& cases, const StudySettings& st) {
  if (cases.empty()) {
    write_file_atomic(join_path(dir, "report.md"), "# millsim study: the fill level and the maximum-vibration point\n\n" + excluded_markdown(st) +
                                                       "No run finished: there is nothing to tabulate, fit or draw.\n");
    return {};
  }
  std::sort(cases.begin(), cases.end(), [](const StudyCase& a, const StudyCase& b) { return a.fill_pct < b.fill_pct; });
  const Scene& base = cases.front().scene;
  // Table 1: the theory (exact cos alpha) at the study's fill levels, and Fig. 3.
  std::vector<double> fills;
  for (const auto& c : cases) fills.push_back(c.fill_pct);
  const auto theory_rows = theory_table(base, fills, CosAlphaRounding::Exact);
  write_theory_outputs(base, theory_rows, CosAlphaRounding::Exact, dir, "table1_theory.csv");
  write_table2_detachment(dir, cases);
  write_table3_power(dir, cases);
  write_table4_dem(dir, cases);
  const bool have_landings = write_study_figures(dir, cases);
  write_fig12_spectra(dir, cases);
  write_vibration_outputs(dir, cases);
  const std::vector<std::string> verdicts = study_verdicts(cases);
  write_study_markdown(dir, cases, st, verdicts, have_landings);
  return verdicts;
}

}  // namespace millsim
