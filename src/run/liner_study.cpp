#include "run/liner_study.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "scene/shell_angle.h"
#include "theory/empirical_power.h"
#include "theory/theory.h"
#include "util/format.h"
#include "util/output.h"
#include "util/plot.h"

namespace millsim {
namespace {

/// A typical dynamic angle of repose of a ball charge, as the study's Table 3 uses it. deg
constexpr double kRepose = 35.0;

std::string f(const char* format, double v) { return format_number(format, v, "nan"); }
const char* tf(bool b) { return b ? "true" : "false"; }

/// The liners that meet every statement, best first: detachment closest to the theory, then power to Bond.
std::vector<std::string> best_liners(const std::vector<LinerResult>& results) {
  std::vector<const LinerResult*> ok;
  for (const auto& r : results)
    if (r.meets_all()) ok.push_back(&r);
  std::sort(ok.begin(), ok.end(), [](const LinerResult* a, const LinerResult* b) {
    const double da = shell_angle_gap_deg(a->summary.number("detach_theta_median_deg"), a->theory_detach_deg);
    const double db = shell_angle_gap_deg(b->summary.number("detach_theta_median_deg"), b->theory_detach_deg);
    if (std::abs(da - db) > 0.5) return da < db;
    return std::abs(a->summary.number("power_kW_full_mill") - a->bond_kW) < std::abs(b->summary.number("power_kW_full_mill") - b->bond_kW);
  });
  std::vector<std::string> best;
  for (const auto* r : ok) best.push_back(r->variant.name);
  return best;
}

}  // namespace

std::vector<LinerVariant> liner_variants() {
  std::vector<LinerVariant> v;
  // A bare faceted shell (the 72 staves) at three wall frictions, without and with rolling resistance
  // (2 mm: about 0.08 of a 25 mm ball's radius, a steel ball on a worn steel liner).
  for (const char* mu : {"0.5", "0.8", "1.0"})
    for (bool roll : {false, true}) {
      LinerVariant x;
      x.name = std::string("bare_mu") + mu + (roll ? "_roll" : "");
      x.what = std::string("bare faceted shell, ball-wall friction ") + mu + (roll ? ", rolling resistance 2 mm" : "");
      x.sets = {"mill.liner.lifters=0", "mill.liner.lifter_height_m=0", "mill.liner.lifter_width_m=0", std::string("contact.ball_wall.friction=") + mu,
                std::string("contact.ball_ball.rolling_friction_m=") + (roll ? "0.002" : "0"),
                std::string("contact.ball_wall.rolling_friction_m=") + (roll ? "0.002" : "0")};
      v.push_back(x);
    }
  // Shallow bars: the wave-like profile of a worn liner, approximated by many low bars.
  struct Bars {
    int n;
    double h, w;  // m
  };
  // 36 bars of 1.5, 1.75 and 1.9 cm: between the 1 cm bars (the outer balls slip and leave early) and the
  // 2 cm bars (they leave late once the charge has settled), where the theory's 127 deg lies (the measured
  // detachments: docs/liners.md, "The result: the settled motion").
  for (const Bars b : {Bars{36, 0.01, 0.03}, Bars{36, 0.015, 0.04}, Bars{36, 0.0175, 0.04}, Bars{36, 0.019, 0.04}, Bars{36, 0.02, 0.04}, Bars{36, 0.04, 0.06},
                       Bars{72, 0.01, 0.03}, Bars{72, 0.02, 0.04}, Bars{72, 0.04, 0.05}, Bars{24, 0.06, 0.08}}) {
    LinerVariant x;
    x.name = "bars" + std::to_string(b.n) + "_" + f("%g", b.h * 100) + "x" + f("%g", b.w * 100) + "cm";
    x.what = std::to_string(b.n) + " bars of " + f("%g", b.h * 100) + " cm height x " + f("%g", b.w * 100) + " cm width" +
             (b.n == 24 ? " (the liner of the paper scenes so far)" : "");
    x.sets = {"mill.liner.lifters=" + std::to_string(b.n), "mill.liner.lifter_height_m=" + f("%g", b.h), "mill.liner.lifter_width_m=" + f("%g", b.w)};
    v.push_back(x);
  }
  // Wave liners, the usual liner of industrial tube mills: n waves of crest height A (troughs on the shell radius),
  // from a mild wave about as high as the chosen bars to one of 6 cm.
  struct Wave {
    int n;
    double a;  // m
  };
  for (const Wave w : {Wave{36, 0.02}, Wave{36, 0.04}, Wave{24, 0.06}}) {
    LinerVariant x;
    x.name = "wave" + std::to_string(w.n) + "_" + f("%g", w.a * 100) + "cm";
    x.what = std::to_string(w.n) + " waves of " + f("%g", w.a * 100) + " cm crest height (wave liner)";
    x.sets = {"mill.liner.kind=wave", "mill.liner.wave_count=" + std::to_string(w.n), "mill.liner.wave_amplitude_m=" + f("%g", w.a)};
    v.push_back(x);
  }
  return v;
}

void judge_liner(LinerResult& r) {
  const Scene& s = r.scene;
  const TheoryPoint th = theory_at_fill(s, s.coal.present ? s.coal.fill_fraction : 0.0, CosAlphaRounding::Exact);
  r.theory_detach_deg = th.detach_theta_deg;
  r.theory_theta_deg = th.theta_deg;
  r.bond_kW = bond_power_kW(s);
  r.hogg_kW = hogg_fuerstenau_power_kW(s, s.balls.load_kg, th.bed.area_fraction, kRepose);
  const Measurements& m = r.summary;
  r.cataracting = m.text("regime") == "cataracting";
  r.detachment_near = shell_angle_gap_deg(m.number("detach_theta_median_deg"), r.theory_detach_deg) <= kDetachToleranceDeg;
  r.ball_c_rides = r.ball_c && shell_angle_gap_deg(r.ball_c->detach_theta_deg, r.theory_detach_deg) <= kBallCToleranceDeg;
  const double p = m.number("power_kW_full_mill");
  r.power_industrial = std::isfinite(p) && std::abs(p - r.bond_kW) <= kPowerBand * r.bond_kW;
}

std::vector<std::string> write_liner_report(const std::string& dir, const std::vector<LinerResult>& results, const std::string& engine) {
  AtomicFile csv(join_path(dir, "liners.csv"));
  csv << "liner,kind,lifters,lifter_height_m,lifter_width_m,wave_count,wave_amplitude_m,ball_wall_friction,rolling_friction_m,regime,cataracting_ball_fraction,"
         "detach_theta_median_deg,detach_theta_se_deg,detach_theta_iqr_deg,theory_detach_deg,detach_speed_median_m_s,ball_C_detach_deg,"
         "shoulder_deg,toe_deg,power_kW,power_se_kW,bond_kW,hogg_fuerstenau_kW,theta_B_median_deg,theta_B_se_deg,theory_theta_deg,"
         "theta_peak_shell_deg,theta_peak_shell_se_deg,cataracting,detachment_near_theory,ball_C_rides,power_industrial,meets_all,wall_s\n";
  std::ostringstream dat;
  std::vector<double> theta_span;  // what the theta_B panel must show, on the branch [90, 450)
  int k = 0;
  for (const auto& r : results) {
    const Measurements& m = r.summary;
    const auto& L = r.scene.mill.liner;
    const double c_detach = r.ball_c ? r.ball_c->detach_theta_deg : NAN;
    const bool bars = L.kind == LinerKind::Bars, wave = L.kind == LinerKind::Wave;
    csv << r.variant.name << "," << enum_name(L.kind) << "," << (bars ? L.lifters : 0) << "," << f("%g", bars ? L.lifter_height_m : 0.0) << ","
        << f("%g", bars ? L.lifter_width_m : 0.0) << "," << (wave ? L.wave_count : 0) << "," << f("%g", wave ? L.wave_amplitude_m : 0.0) << ","
        << f("%g", r.scene.contact[PairType::BallWall].friction) << ","
        << f("%g", r.scene.contact[PairType::BallWall].rolling_friction_m) << "," << m.text("regime") << ","
        << f("%.3f", m.number("cataracting_ball_fraction")) << "," << f("%.2f", m.number("detach_theta_median_deg")) << ","
        << f("%.2f", m.se("detach_theta_median_deg")) << "," << f("%.2f", m.number("detach_theta_iqr_deg")) << "," << f("%.2f", r.theory_detach_deg)
        << "," << f("%.3f", m.number("detach_speed_median_m_s")) << "," << f("%.2f", c_detach) << "," << f("%.1f", m.number("shoulder_deg")) << ","
        << f("%.1f", m.number("toe_deg")) << "," << f("%.1f", m.number("power_kW_full_mill")) << "," << f("%.1f", m.se("power_kW_full_mill")) << ","
        << f("%.1f", r.bond_kW) << "," << f("%.1f", r.hogg_kW) << "," << theta_text(m.number("theta_B_median_deg"), 2) << ","
        << f("%.2f", m.se("theta_B_median_deg")) << "," << theta_text(r.theory_theta_deg, 2) << "," << theta_text(m.number("theta_peak_shell_deg"), 2) << ","
        << f("%.2f", m.se("theta_peak_shell_deg")) << "," << tf(r.cataracting) << "," << tf(r.detachment_near) << "," << tf(r.ball_c_rides) << ","
        << tf(r.power_industrial) << "," << tf(r.meets_all()) << "," << f("%.1f", r.wall_s) << "\n";
    // liners.dat's angles of B on the branch [90, 450), so that liners either side of C plot in one piece
    const double th = shell_theta_unwrapped_deg(m.number("theta_B_median_deg")), th_se = m.se("theta_B_median_deg");
    const double th_theory = shell_theta_unwrapped_deg(r.theory_theta_deg);
    dat << k++ << " \"" << r.variant.name << "\" " << f("%.3f", m.number("detach_theta_median_deg")) << " " << f("%.3f", m.se("detach_theta_median_deg"))
        << " " << f("%.3f", th) << " " << f("%.3f", th_se) << " " << f("%.3f", r.theory_detach_deg) << " " << f("%.3f", th_theory) << "\n";
    theta_span.insert(theta_span.end(), {th - th_se, th + th_se, th_theory});
  }
  csv.commit();

  const std::vector<std::string> best = best_liners(results);
  std::ostringstream md;
  md << "# Liner study: which liner makes the paper's mill behave as the paper says?\n\n"
     << "Engine " << engine << "; the 0 % scene with each liner; shell angles from the bottom point C in the direction of rotation (deg). "
     << "The four statements of the paper about its charge, and the bounds used: cataracting regime; median detachment within "
     << f("%g", kDetachToleranceDeg) << " deg of the theory (Davis); ball C's first flight leaving within " << f("%g", kBallCToleranceDeg)
     << " deg of it (it \"clings to the wall\" up to there); full-mill power within " << f("%g", 100 * kPowerBand)
     << " % of Bond's. The theta of B each liner gives is reported, never used to choose.\n\n"
     << "| liner | regime | detachment, deg (theory) | ball C leaves, deg | power kW (Bond, H-F) | shoulder / toe, deg | theta_B, deg (theory) | "
        "shell peak, deg | meets |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    const Measurements& m = r.summary;
    md << "| " << r.variant.what << " | " << m.text("regime") << " | " << f("%.1f", m.number("detach_theta_median_deg")) << " ± "
       << f("%.1f", m.se("detach_theta_median_deg")) << " (" << f("%.1f", r.theory_detach_deg) << ") | "
       << (r.ball_c ? f("%.1f", r.ball_c->detach_theta_deg) : std::string("no flight")) << " | " << f("%.0f", m.number("power_kW_full_mill")) << " ± "
       << f("%.0f", m.se("power_kW_full_mill")) << " (" << bond_power_cell(r.scene, "%.0f") << ", " << f("%.0f", r.hogg_kW) << ") | "
       << f("%.0f", m.number("shoulder_deg")) << " / " << f("%.0f", m.number("toe_deg")) << " | " << theta_text(m.number("theta_B_median_deg")) << " ± "
       << f("%.1f", m.se("theta_B_median_deg")) << " (" << theta_text(r.theory_theta_deg) << ") | " << theta_text(m.number("theta_peak_shell_deg")) << " | "
       << (r.cataracting ? "C" : "-") << (r.detachment_near ? "D" : "-") << (r.ball_c_rides ? "B" : "-") << (r.power_industrial ? "P" : "-") << " |\n";
  }
  md << "\nmeets: C cataracting, D detachment near the theory, B ball C rides the wall to it, P power of the industrial order.\n\n";
  for (const auto& r : results)  // the variants share the mill's speed and load: one reason at most
    if (const std::string why = bond_power_out_of_range(r.scene); !why.empty()) {
      md << "Bond none: " << why << "; so no liner meets P, which is judged against Bond's power.\n\n";
      break;
    }
  if (best.empty())
    md << "**No liner of the table meets all four statements.**\n";
  else {
    md << "**Liners that meet all four statements**, best first (detachment closest to the theory, then power closest to Bond's): ";
    for (size_t i = 0; i < best.size(); ++i) md << (i ? ", " : "") << best[i];
    md << ".\n";
  }
  write_file_atomic(join_path(dir, "liners.md"), md.str());

  if (gnuplot_available()) {
    write_file_atomic(join_path(dir, "liners.dat"), dat.str());
    std::ostringstream gp;
    gp << gnuplot_png_terminal(1100, 800) << "\nset output outfile\nset multiplot layout 2,1\nset grid ytics\nset key outside right top\n"
       << "set xtics rotate by -35 font ',9' noenhanced\nset xrange [-0.5:" << results.size() - 0.5 << "]\n"
       << "set ylabel 'detachment angle, deg'\nplot 'liners.dat' using 1:3:4:xtic(2) with yerrorbars pt 7 title 'median detachment (SE)', "
          "'' using 1:7 with linespoints dt 2 title 'theory (Davis)'\n"
       << gnuplot_theta_axis(theta_span) << "set ylabel 'theta of B, deg'\nplot 'liners.dat' using 1:5:6:xtic(2) with yerrorbars pt 7 title 'median theta_B (SE)', "
          "'' using 1:8 with linespoints dt 2 title 'theory'\nunset multiplot\n";
    run_gnuplot(dir, "liners.png", gp.str());
  }
  return best;
}

}  // namespace millsim
