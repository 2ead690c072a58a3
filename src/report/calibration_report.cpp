#include "report/calibration_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "run/calibration.h"
#include "util/format.h"
#include "util/output.h"
#include "scene/shell_angle.h"
#include "util/plot.h"

namespace millsim {
namespace {

std::string fmt(const char* f, double v) { return format_number(f, v, "n/a"); }

/// A reading's value as the tables print it: an angle in [0, 360) (theta_text; the fits take it on the branch
/// [90, 450)), the power as it is.
std::string value_text(const std::string& reading, double v, int decimals) {
  return std::string(reading_unit(reading)) == "deg" ? theta_text(v, decimals, "n/a") : fmt(("%." + std::to_string(decimals) + "f").c_str(), v);
}

/// Baseline (non-holdout) runs sorted by fill.
std::vector<const CalibrationRun*> runs_of(const std::vector<CalibrationRun>& runs, const std::string& variant, bool holdout) {
  std::vector<const CalibrationRun*> out;
  for (const auto& r : runs)
    if (r.variant == variant && r.holdout == holdout) out.push_back(&r);
  std::sort(out.begin(), out.end(), [](auto* a, auto* b) { return a->fill_pct < b->fill_pct; });
  return out;
}

/// A run of `variant` at `fill`; the baseline stands in for a variant that does not change a fill level
/// (coal variants at 0 %).
const CalibrationRun* find_run(const std::vector<CalibrationRun>& runs, const std::string& variant, double fill) {
  for (const auto& r : runs)
    if (!r.holdout && r.variant == variant && std::abs(r.fill_pct - fill) < 1e-9) return &r;
  return nullptr;
}

/// One robustness row: a variant's reading at a fill level, estimated with the baseline's line.
struct RobustnessRow {
  std::string variant, reading;
  double fill, value, se, base_value, est, lo, hi;  // %, reading unit, reading unit, reading unit, %, %, %
  double base_se;                                  // the baseline value's standard error. reading unit
  bool stand_in;                                   // the baseline run stands in (the variant does not change this fill)
};

/// Everything the calibration's outputs are written from, computed once.
struct CalibrationTables {
  std::vector<const CalibrationRun*> base;   ///< baseline runs (fitted), by fill
  std::vector<const CalibrationRun*> held;   ///< held-out baseline runs, by fill
  std::map<std::string, LinearFit> fit;      ///< per reading
  std::map<std::string, double> typical_se;  ///< per reading: mean standard error of the baseline points
  std::vector<RobustnessRow> rob;
};

CalibrationTables compute_calibration(const std::vector<CalibrationRun>& runs, const std::vector<CalibrationVariant>& variants) {
  CalibrationTables T;
  T.base = runs_of(runs, "baseline", false);
  T.held = runs_of(runs, "baseline", true);
  for (const auto& name : calibration_readings()) {
    std::vector<double> x, y, se;
    double sum_se = 0;
    int n_se = 0;
    for (const auto* r : T.base) {
      const Reading rd = read_reading(r->summary, name);
      x.push_back(r->fill_pct), y.push_back(rd.value), se.push_back(rd.se);
      if (std::isfinite(rd.se)) sum_se += rd.se, ++n_se;
    }
    T.fit[name] = weighted_line_fit(x, y, se);
    T.typical_se[name] = n_se ? sum_se / n_se : NAN;
  }
  // Robustness: each variant's readings estimated with the baseline's lines.
  for (const auto& v : variants) {
    if (v.name == "baseline") continue;
    for (const auto* b : T.base) {
      const CalibrationRun* r = find_run(runs, v.name, b->fill_pct);
      if (!r) r = b;  // the variant does not change this fill level (no coal at 0 %)
      for (const auto& n : calibration_readings()) {
        const Reading rd = read_reading(r->summary, n), bd = read_reading(b->summary, n);
        const FillEstimate e = estimate_fill(T.fit.at(n), rd.value, rd.se);
        T.rob.push_back({v.name, n, b->fill_pct, rd.value, rd.se, bd.value, e.fill_pct, e.lo_pct, e.hi_pct, bd.se, r == b});
      }
    }
  }
  return T;
}

/// True when some baseline run gives `reading` a value.
bool any_measured(const CalibrationTables& T, const std::string& reading) {
  for (const auto* r : T.base)
    if (std::isfinite(read_reading(r->summary, reading).value)) return true;
  return false;
}

/// calibration.json: what `millsim estimate` reads (the lines, the points and the typical errors).
void write_calibration_json(const std::string& dir, const CalibrationTables& T, const CalibrationSettings& st) {
  nlohmann::json cj;
  cj["scene"] = st.scene;
  cj["engine"] = st.engine;
  cj["coal_radius_m"] = st.coal_radius_m;
  cj["overrides"] = st.overrides;
  cj["angle_convention"] = "theta from the bottom point C in the direction of the shell's rotation, deg, unwrapped into [90, 450)";
  for (const auto* r : T.base) {
    cj["fills_pct"].push_back(r->fill_pct);
    cj["theory"].push_back({{"fill_pct", r->fill_pct}, {"theta_deg", r->theory_theta_deg}});
  }
  for (const auto& name : calibration_readings()) {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto* r : T.base) {
      const Reading rd = read_reading(r->summary, name);
      pts.push_back({{"fill_pct", r->fill_pct}, {"value", json_number(rd.value)}, {"se", json_number(rd.se)}});
    }
    cj["readings"][name] = {
        {"unit", reading_unit(name)}, {"points", pts}, {"fit", to_json(T.fit.at(name))}, {"typical_se", json_number(T.typical_se.at(name))}};
  }
  write_file_atomic(join_path(dir, "calibration.json"), cj.dump(2) + "\n");
}

/// calibration.csv, robustness.csv and holdout.csv.
void write_calibration_csvs(const std::string& dir, const CalibrationTables& T) {
  const auto& names = calibration_readings();
  const auto& base = T.base;
  const auto& held = T.held;
  const auto& rob = T.rob;
  const auto& fit = T.fit;
  {
    AtomicFile t(join_path(dir, "calibration.csv"));
    t << "fill_pct,theta_B_theory_deg";
    for (const auto& n : names) t << "," << n << "_" << reading_unit(n) << "," << n << "_se_" << reading_unit(n);
    t << ",flights_landing,shell_impacts,run_dir\n";
    for (const auto* r : base) {
      t << fmt("%g", r->fill_pct) << "," << theta_text(r->theory_theta_deg, 3, "n/a");
      for (const auto& n : names) {
        const Reading rd = read_reading(r->summary, n);
        t << "," << value_text(n, rd.value, 3) << "," << fmt("%.3f", rd.se);
      }
      t << "," << r->summary.count("flights_landing") << "," << r->summary.count("shell_impacts") << "," << r->run_dir << "\n";
    }
    t.commit();
  }
  if (!rob.empty()) {
    AtomicFile t(join_path(dir, "robustness.csv"));
    t << "variant,fill_pct,reading,unit,value,se,baseline_value,baseline_se,shift,fill_estimated_pct,fill_error_pct,fill_lo_pct,fill_hi_pct\n";
    for (const auto& r : rob)
      t << r.variant << "," << fmt("%g", r.fill) << "," << r.reading << "," << reading_unit(r.reading) << "," << value_text(r.reading, r.value, 3) << ","
        << fmt("%.3f", r.se) << "," << value_text(r.reading, r.base_value, 3) << "," << fmt("%.3f", r.base_se) << "," << fmt("%.3f", r.value - r.base_value) << "," << fmt("%.2f", r.est) << ","
        << fmt("%.2f", r.est - r.fill) << "," << fmt("%.2f", r.lo) << "," << fmt("%.2f", r.hi) << "\n";
    t.commit();
  }
  if (!held.empty()) {
    AtomicFile t(join_path(dir, "holdout.csv"));
    t << "fill_pct,reading,unit,value,se,fill_estimated_pct,fill_sd_pct,fill_lo_pct,fill_hi_pct,within_interval\n";
    for (const auto* r : held)
      for (const auto& n : names) {
        const Reading rd = read_reading(r->summary, n);
        const FillEstimate e = estimate_fill(fit.at(n), rd.value, rd.se);
        t << fmt("%g", r->fill_pct) << "," << n << "," << reading_unit(n) << "," << value_text(n, rd.value, 3) << "," << fmt("%.3f", rd.se) << ","
          << fmt("%.2f", e.fill_pct) << "," << fmt("%.2f", e.sd_pct) << "," << fmt("%.2f", e.lo_pct) << "," << fmt("%.2f", e.hi_pct) << ","
          << (!e.ok ? "n/a" : r->fill_pct >= e.lo_pct && r->fill_pct <= e.hi_pct ? "1" : "0") << "\n";
      }
    t.commit();
  }
}

/// calibration.png, calibration_power.png and robustness.png (gnuplot, when present).
void plot_calibration(const std::string& dir, const CalibrationTables& T, const std::vector<CalibrationVariant>& variants,
                      const CalibrationSettings& st) {
  const auto& names = calibration_readings();
  const auto& base = T.base;
  const auto& rob = T.rob;
  const auto& fit = T.fit;
  if (gnuplot_available() && !base.empty()) {
    const std::string head =
        gnuplot_png_terminal(1000, 650) +
        "set output outfile\nset termoption noenhanced\nset datafile separator ','\nset grid\nset key box opaque outside right\n";
    // The angle axis on the branch [90, 450) that the readings and lines are fitted on, its ticks read as the
    // tables print them (calibration.csv: in [0, 360), taken back to the branch by u()).
    std::vector<double> span;
    for (const auto* r : base) {
      span.push_back(shell_theta_unwrapped_deg(r->theory_theta_deg));
      for (const auto& n : names)
        if (n != "power") span.push_back(read_reading(r->summary, n).value);
    }
    std::ostringstream gp;
    gp << head << gnuplot_theta_axis(span) << "set title 'Calibration: angle of maximum vibration against fill level (" << st.engine << ")'\n"
       << "set xlabel 'fill level (%)'\nset ylabel 'θ from C in the rotation direction (°)'\nset offsets 1, 1, 0, 0\n";
    // calibration.csv: fill, theory, then each reading's value and standard error (columns 3 + 2 k, 4 + 2 k).
    const char* colors[] = {"#d62728", "#ff7f0e", "#1f77b4", "#2ca02c", "#8c564b"};
    auto column = [&](const std::string& n) { return 3 + 2 * int(std::find(names.begin(), names.end(), n) - names.begin()); };
    gp << "plot 'calibration.csv' skip 1 using 1:(u($2)) with linespoints lw 2 lc rgb 'black' title 'theory (paper, Sect. 2)'";
    int k = 0;
    for (const auto& n : names) {
      if (n == "power") continue;
      const char* colour = colors[k++ % 5];
      if (!any_measured(T, n)) continue;  // a reading no run gives (the shell model off, or Bullet's step) is no series
      const int c = column(n);
      gp << ", '' skip 1 using 1:(u($" << c << ")):" << c + 1 << " with yerrorbars pt 7 lc rgb '" << colour << "' title '" << n << "'";
      if (fit.at(n).ok) gp << ", " << fit.at(n).a << " + " << fit.at(n).b << "*x with lines dt 2 lc rgb '" << colour << "' notitle";
    }
    gp << "\n";
    run_gnuplot(dir, "calibration.png", gp.str());
    std::ostringstream pp;
    pp << head << "set title 'Calibration: drive power against fill level (" << st.engine << ")'\nset xlabel 'fill level (%)'\n"
       << "set ylabel 'power of the full mill (kW)'\nset offsets 1, 1, 0, 0\nplot 'calibration.csv' skip 1 using 1:" << column("power") << ":"
       << column("power") + 1 << " with yerrorbars pt 7 lc rgb '#9467bd' title 'power'";
    if (fit.at("power").ok) pp << ", " << fit.at("power").a << " + " << fit.at("power").b << "*x with lines dt 2 lc rgb '#9467bd' notitle";
    pp << "\n";
    run_gnuplot(dir, "calibration_power.png", pp.str());
    if (!rob.empty()) {
      std::ostringstream rp;
      std::vector<std::string> panels = {"theta_B", "shell_peak", "power"};
      if (any_measured(T, "vibration4_peak")) panels.insert(panels.begin() + 2, "vibration4_peak");
      if (any_measured(T, "vibration_peak")) panels.insert(panels.begin() + 2, "vibration_peak");
      rp << gnuplot_png_terminal(500 * int(panels.size()), 520)
         << "set output outfile\nset termoption noenhanced\nset datafile separator ','\nset grid\nset key box opaque outside bottom center "
            "horizontal\n"
         << "set multiplot layout 1," << panels.size() << " title 'Robustness: fill level estimated with the baseline calibration, minus the true fill'\n"
         << "set xlabel 'true fill level (%)'\nset ylabel 'estimate - true (% fill)'\nset offsets 1, 1, 1, 1\n";
      for (const std::string& n : panels) {
        rp << "set title '" << n << "'\nplot ";
        int k = 0;
        for (const auto& v : variants) {
          if (v.name == "baseline") continue;
          rp << (k ? ", " : "") << "'robustness.csv' skip 1 using 2:((strcol(1) eq '" << v.name << "' && strcol(3) eq '" << n
             << "') ? $11 : 1/0) with points pt " << 5 + 2 * k << " ps 1.5 title '" << v.name << "'";
          ++k;
        }
        rp << ", 0 with lines lc rgb 'black' notitle\n";
      }
      rp << "unset multiplot\n";
      run_gnuplot(dir, "robustness.png", rp.str());
    }
  }
}

/// report.md's robustness section: the fill each variant's runs read with the baseline calibration.
void robustness_markdown(std::ostream& md, const CalibrationTables& T, const std::vector<CalibrationVariant>& variants, std::vector<std::string>& verdict) {
  const auto& names = calibration_readings();
  const auto& rob = T.rob;
  md << "\n## Robustness: fill estimated with the baseline calibration\n\n";
  for (const auto& v : variants)
    if (v.name != "baseline") md << "- `" << v.name << "`: " << v.description << "\n";
  // The shift of a reading from the baseline's at the same fill, averaged over the fill levels the variant
  // changes, with its standard error from both runs' errors: the variant affects the reading when the mean
  // shift lies more than 2 standard errors from 0 (Part II's claim for the angle: the ball load and wet coal
  // do not).
  md << "\n| variant | reading | mean shift ± se | affected at 2 se | mean fill error % | largest |fill error| % |\n|---|---|---|---|---|---|\n";
  for (const auto& v : variants) {
    if (v.name == "baseline") continue;
    for (const auto& n : names) {
      double s = 0, var = 0, e = 0, m = 0;
      int k = 0, ks = 0;
      bool all_se = true;
      for (const auto& r : rob) {
        if (r.variant != v.name || r.reading != n) continue;
        if (!r.stand_in && std::isfinite(r.value) && std::isfinite(r.base_value))
          s += r.value - r.base_value, var += r.se * r.se + r.base_se * r.base_se, all_se = all_se && std::isfinite(r.se + r.base_se), ++ks;
        if (std::isfinite(r.est)) e += r.est - r.fill, m = std::max(m, std::abs(r.est - r.fill)), ++k;
      }
      const double shift = ks ? s / ks : NAN, shift_se = ks && all_se ? std::sqrt(var) / ks : NAN;
      const std::string affected = !std::isfinite(shift_se) ? "n/a" : std::abs(shift) > 2 * shift_se ? "yes" : "no";
      md << "| " << v.name << " | " << n << " | " << fmt("%.2f", shift) << " ± " << fmt("%.2f", shift_se) << " " << reading_unit(n) << " | "
         << affected << " | " << fmt("%.1f", k ? e / k : NAN) << " | " << fmt("%.1f", k ? m : NAN) << " |\n";
      if (n == "theta_B" || n == "shell_peak" || n == "vibration_peak" || n == "vibration4_peak" || n == "power")
        verdict.push_back(v.name + ", " + n + ": shift " + fmt("%.2f", shift) + " +- " + fmt("%.2f", shift_se) + " " + reading_unit(n) +
                          (affected == "n/a" ? "" : affected == "yes" ? " (affected at 2 se)" : " (not affected at 2 se)") + "; mean fill error " +
                          fmt("%.1f", k ? e / k : NAN) + " %, largest " + fmt("%.1f", k ? m : NAN) + " %");
    }
  }
}

/// report.md; returns the verdict lines.
std::vector<std::string> write_calibration_markdown(const std::string& dir, const CalibrationTables& T, const std::vector<CalibrationRun>& runs,
                                                    const std::vector<CalibrationVariant>& variants, const CalibrationSettings& st) {
  std::vector<std::string> verdict;
  const auto& names = calibration_readings();
  const auto& base = T.base;
  const auto& held = T.held;
  const auto& rob = T.rob;
  const auto& fit = T.fit;
  const auto& typical_se = T.typical_se;
  std::ostringstream md;
  md << "# Fill-level calibration: " << st.scene << "\n\n"
     << "Engine " << st.engine << ", coal r = " << st.coal_radius_m << " m, " << runs.size() << " runs, " << st.jobs << " in parallel, "
     << fmt("%.0f", st.wall_s) << " s wall. Angles: theta from the bottom point C in the direction of the shell's rotation (deg). "
     << "Each reading's standard error is its sampling error within one run (theta_B: the median's, from the IQR and the number of "
        "landing flights; peaks: from the peaks of 0.5 s blocks; power: from block means).\n\n"
     << "## Calibration curve (baseline)\n\n| fill % | theory deg |";
  for (const auto& n : names) md << " " << n << " " << reading_unit(n) << " |";
  md << "\n|---|---|";
  for (size_t k = 0; k < names.size(); ++k) md << "---|";
  md << "\n";
  for (const auto* r : base) {
    md << "| " << fmt("%g", r->fill_pct) << " | " << theta_text(r->theory_theta_deg, 1, "n/a") << " |";
    for (const auto& n : names) {
      const Reading rd = read_reading(r->summary, n);
      md << " " << (n == "power" ? fmt("%.4g", rd.value) : theta_text(rd.value, 1, "n/a")) << " ± " << fmt(n == "power" ? "%.2g" : "%.1f", rd.se) << " |";
    }
    md << "\n";
  }
  md << "\n## Lines (weighted least squares) and what one run resolves\n\n| reading | slope per % fill | intercept | chi2/dof scale | "
        "typical se | fill resolution (95 %, one run) |\n|---|---|---|---|---|---|\n";
  for (const auto& n : names) {
    const LinearFit& f = fit.at(n);
    const double res = f.ok && f.b != 0 ? 1.96 * typical_se.at(n) / std::abs(f.b) : NAN;
    if (!f.ok) {
      md << "| " << n << " | no line (fewer than two points with a standard error) | | | | |\n";
      verdict.push_back(n + ": no calibration line (fewer than two fill levels with a value and a standard error; peaks need >= 3 blocks of 0.5 s)");
      continue;
    }
    md << "| " << n << " | " << fmt("%.3f", f.b) << " ± " << fmt("%.3f", std::sqrt(f.var_b)) << " | " << value_text(n, f.a, 2) << " | "
       << fmt("%.2f", f.scale) << " | " << fmt("%.2f", typical_se.at(n)) << " | ±" << fmt("%.1f", res) << " % |\n";
    const bool resolved = std::abs(f.b) > 2 * std::sqrt(f.var_b);
    verdict.push_back(n + ": " + fmt("%.3f", f.b) + " +- " + fmt("%.3f", std::sqrt(f.var_b)) + " " + reading_unit(n) + " per % fill, " +
                      (resolved ? "resolved" : "NOT resolved") + " at 2 se; one run reads the fill to +-" + fmt("%.1f", res) + " % (95 %)");
  }
  if (!held.empty()) {
    md << "\n## Held-out fill levels estimated back\n\n| true fill % | reading | value | estimate % | 95 % interval | within "
          "|\n|---|---|---|---|---|---|\n";
    for (const auto* r : held)
      for (const auto& n : names) {
        const Reading rd = read_reading(r->summary, n);
        const FillEstimate e = estimate_fill(fit.at(n), rd.value, rd.se);
        const bool in = e.ok && r->fill_pct >= e.lo_pct && r->fill_pct <= e.hi_pct;
        md << "| " << fmt("%g", r->fill_pct) << " | " << n << " | " << fmt("%.1f", rd.value) << " | " << fmt("%.1f", e.fill_pct) << " | ["
           << fmt("%.1f", e.lo_pct) << ", " << fmt("%.1f", e.hi_pct) << "] | " << (!e.ok ? "n/a" : in ? "yes" : "no") << " |\n";
        // Without a calibration line for the reading there is no estimate to hold the true fill against.
        const std::string where = !e.ok ? " (no estimate: no calibration line)" : in ? "" : " (true fill outside)";
        verdict.push_back("held-out " + fmt("%g", r->fill_pct) + " %, " + n + ": estimated " + fmt("%.1f", e.fill_pct) + " % [" +
                          fmt("%.1f", e.lo_pct) + ", " + fmt("%.1f", e.hi_pct) + "]" + where);
      }
  }
  if (!rob.empty()) robustness_markdown(md, T, variants, verdict);
  md << "\nFiles: calibration.csv, calibration.json (read by `millsim estimate`), calibration.png, calibration_power.png"
     << (rob.empty() ? "" : ", robustness.csv, robustness.png") << (held.empty() ? "" : ", holdout.csv") << "; the runs under runs/.\n";
  write_file_atomic(join_path(dir, "report.md"), md.str());
  return verdict;
}

}  // namespace

std::vector<std::string> write_calibration_report(const std::string& dir, const std::vector<CalibrationRun>& runs,
                                                  const std::vector<CalibrationVariant>& variants, const CalibrationSettings& st) {
  const CalibrationTables T = compute_calibration(runs, variants);
  write_calibration_json(dir, T, st);
  write_calibration_csvs(dir, T);
  plot_calibration(dir, T, variants, st);
  return write_calibration_markdown(dir, T, runs, variants, st);
}

}  // namespace millsim
