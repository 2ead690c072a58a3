#include "run/convergence.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <iostream>
#include <set>
#include <sstream>

#include "observe/measurement_catalogue.h"
#include "scene/shell_angle.h"
#include "util/format.h"
#include "util/output.h"
#include "util/plot.h"

namespace millsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(const char* f, double v) { return format_number(f, v); }

bool run_ok(const ConvergenceRun& r) { return !r.summary.flag("failed") && !r.summary.flag("partial"); }

}  // namespace

std::vector<std::string> stiffness_scale_sets(const Scene& s, double scale) {
  const DemSettings& d = s.engine.dem;
  if (d.contact_law == DemContactLaw::Linear && d.stiffness == DemStiffness::ContactTime)
    return {"engine.dem.contact_time_s=" + fmt("%.9g", d.contact_time_s / std::sqrt(scale))};
  if (d.contact_law == DemContactLaw::Linear && d.stiffness == DemStiffness::Constant) return {"engine.dem.stiffness_N_m=" + fmt("%.9g", d.stiffness_N_m * scale)};
  return {"materials.ball.youngs_modulus_Pa=" + fmt("%.9g", s.materials.ball.youngs_modulus_Pa * scale),
          "materials.coal.youngs_modulus_Pa=" + fmt("%.9g", s.materials.coal.youngs_modulus_Pa * scale),
          "materials.liner.youngs_modulus_Pa=" + fmt("%.9g", s.materials.liner.youngs_modulus_Pa * scale)};
}

std::vector<ConvergenceSetting> convergence_settings(EngineKind engine, bool quick, const Scene& base) {
  std::vector<ConvergenceSetting> s;
  if (engine == EngineKind::Bullet) {
    const std::string e = "bullet";
    s.push_back({e, "default", 0, {}, true});
    const std::vector<double> dts =
        quick ? std::vector<double>{1.0 / 240, 1.0 / 1000} : std::vector<double>{1.0 / 250, 1.0 / 500, 1.0 / 1000, 1.0 / 2000, 1.0 / 5000};
    for (double dt : dts) s.push_back({e, "dt_s", dt, {"engine.dt_s=" + fmt("%.9g", dt)}, false});
    const std::vector<int> its = quick ? std::vector<int>{20} : std::vector<int>{20, 50};
    for (int it : its) s.push_back({e, "solver_iterations", double(it), {"engine.bullet.solver_iterations=" + std::to_string(it)}, false});
    // Reference: the finest of both knobs; its check one notch coarser in both.
    // Since the drum's velocity is set exactly (bullet_engine.cpp), Bullet converges with the step: the
    // reference is 1/10 000 s, the finest step of the ladder the issue asked for.
    const double ref_dt = quick ? 1.0 / 2000 : 1.0 / 10000, chk_dt = quick ? 1.0 / 1000 : 1.0 / 5000;
    const int ref_it = 50, chk_it = 20;
    s.push_back({e, "reference", ref_dt, {"engine.dt_s=" + fmt("%.9g", ref_dt), "engine.bullet.solver_iterations=" + std::to_string(ref_it)}, false});
    s.push_back(
        {e, "reference_check", chk_dt, {"engine.dt_s=" + fmt("%.9g", chk_dt), "engine.bullet.solver_iterations=" + std::to_string(chk_it)}, false});
  } else {
    const std::string e = "dem";
    s.push_back({e, "default", 0, {}, true});
    // The default is 0.1: one coarser rung (0.2 meets the acceptance on the lab and paper scenes but fails
    // the stability suite, docs/stability.md), then finer ones.
    const std::vector<double> fr = quick ? std::vector<double>{0.2, 0.05} : std::vector<double>{0.2, 0.05, 0.025};
    for (double f : fr) s.push_back({e, "dt_fraction", f, {"engine.dem.dt_fraction=" + fmt("%.9g", f)}, false});
    // The stiffness, as a factor on the scene's (its moduli, or the stiffness of its rule): x 1/16, 1/4 and 4
    // make every contact 4x, 2x and 1/2x as long (the ladder of contact times 4, 2 and 0.5 ms about the
    // default 1 ms it stood for); the reference is x 16 at the finest step.
    const std::vector<double> ks = quick ? std::vector<double>{0.25} : std::vector<double>{1.0 / 16, 0.25, 4.0};
    for (double k : ks) s.push_back({e, "stiffness_scale", k, stiffness_scale_sets(base, k), false});
    const double ref_f = quick ? 0.025 : 0.0125, chk_f = quick ? 0.05 : 0.025;
    const double ref_k = quick ? 4.0 : 16.0, chk_k = quick ? 1.0 : 4.0;
    std::vector<std::string> ref = stiffness_scale_sets(base, ref_k), chk = stiffness_scale_sets(base, chk_k);
    ref.push_back("engine.dem.dt_fraction=" + fmt("%.9g", ref_f));
    chk.push_back("engine.dem.dt_fraction=" + fmt("%.9g", chk_f));
    s.push_back({e, "reference", ref_f, ref, false});
    s.push_back({e, "reference_check", chk_f, chk, false});
  }
  return s;
}

const std::vector<ConvergenceMetric>& convergence_metrics() {
  static const std::vector<ConvergenceMetric> m = {
      {"power_W_per_m", true, 0.05},           {"shoulder_deg", false, 3.0},       {"toe_deg", false, 3.0},
      {"detach_theta_median_deg", false, 3.0}, {"theta_B_median_deg", false, 3.0}, {"impact_speed_median_m_s", true, 0.0},
  };
  return m;
}

std::vector<ConvergenceError> convergence_errors(const std::vector<ConvergenceRun>& runs, const std::string& reference_engine) {
  std::vector<ConvergenceError> out;
  for (const auto& r : runs) {
    const ConvergenceRun* ref = nullptr;
    const std::string& re = reference_engine.empty() ? r.setting.engine : reference_engine;
    for (const auto& q : runs)
      if (q.setting.engine == re && q.setting.knob == "reference") ref = &q;
    for (const auto& m : convergence_metrics()) {
      ConvergenceError e;
      e.engine = r.setting.engine;
      e.knob = r.setting.knob;
      e.value = r.setting.value;
      e.wall_s = r.wall_s;
      e.metric = m.key;
      e.measured = run_ok(r) ? r.summary.number(m.key) : kNaN;
      const double refv = ref && run_ok(*ref) ? ref->summary.number(m.key) : kNaN;
      // The sampling error each run published with the metric (power: block means; medians: from the IQR).
      const double se_r = r.summary.se(m.key), se_ref = ref ? ref->summary.se(m.key) : kNaN;
      // Shell angles (deg) are compared round the circle: a toe at 2 deg is 8 deg from one at 354 deg.
      const std::string key = m.key;
      const bool angle = key.size() > 4 && key.compare(key.size() - 4, 4, "_deg") == 0;
      e.error = angle ? shell_angle_gap_deg(e.measured, refv) : std::abs(e.measured - refv);
      if (!std::isfinite(e.measured) || !std::isfinite(refv)) e.error = kNaN;
      // The reference against itself differs by exactly 0: no sampling error.
      e.noise = &r == ref ? 0.0 : std::sqrt(se_r * se_r + se_ref * se_ref);
      if (m.relative) {
        e.error /= std::abs(refv);
        e.noise /= std::abs(refv);
      }
      if (m.tolerance > 0) e.judged = judge_equivalence(e.error, e.noise, m.tolerance);
      out.push_back(e);
    }
  }
  return out;
}

double normalised_error(const std::vector<ConvergenceError>& errors, const std::string& engine, const std::string& knob, double value) {
  double worst = 0;
  bool any = false;
  for (const auto& e : errors) {
    if (e.engine != engine || e.knob != knob || e.value != value) continue;
    for (const auto& m : convergence_metrics()) {
      if (m.key != e.metric || m.tolerance <= 0) continue;
      if (!std::isfinite(e.error)) return kNaN;
      worst = std::max(worst, e.error / m.tolerance);
      any = true;
    }
  }
  return any ? worst : kNaN;
}

Verdict convergence_verdict(const std::vector<ConvergenceError>& errors, const std::string& engine, const std::string& knob, double value) {
  std::vector<Verdict> v;
  for (const auto& e : errors)
    if (e.engine == engine && e.knob == knob && e.value == value) v.push_back(e.judged.verdict);
  return overall_verdict(v);
}

bool meets_tolerance(const std::vector<ConvergenceError>& errors, const std::string& engine, const std::string& knob, double value) {
  return convergence_verdict(errors, engine, knob, value) == Verdict::Pass;
}

std::vector<size_t> pareto_front(const std::vector<ConvergenceRun>& runs, const std::vector<ConvergenceError>& errors, const std::string& engine) {
  std::vector<size_t> idx;
  for (size_t i = 0; i < runs.size(); ++i) {
    const auto& a = runs[i].setting;
    if (a.engine != engine || a.knob == "reference") continue;
    const double ea = normalised_error(errors, a.engine, a.knob, a.value);
    if (!std::isfinite(ea)) continue;
    bool dominated = false;
    for (size_t j = 0; j < runs.size() && !dominated; ++j) {
      const auto& b = runs[j].setting;
      if (j == i || b.engine != engine || b.knob == "reference") continue;
      const double eb = normalised_error(errors, b.engine, b.knob, b.value);
      dominated = std::isfinite(eb) && runs[j].wall_s <= runs[i].wall_s && eb <= ea && (runs[j].wall_s < runs[i].wall_s || eb < ea);
    }
    if (!dominated) idx.push_back(i);
  }
  std::sort(idx.begin(), idx.end(), [&](size_t x, size_t y) { return runs[x].wall_s < runs[y].wall_s; });
  return idx;
}

namespace {

/// The unit of a setting's value: the knob's (the reference rows carry the time step, Bullet's in s, the
/// spring-dashpot engine's as a fraction of the contact time; "" for the engine's defaults, value 0).
std::string setting_unit(const std::string& engine, const std::string& knob) {
  if (knob == "dt_s") return "s";
  if (knob == "solver_iterations") return "count";
  if (knob == "dt_fraction") return "1";
  if (knob == "reference" || knob == "reference_check") return engine == "bullet" ? "s" : "1";
  return "";
}

/// The unit of a metric (the measurement catalogue's) and of its error ("1" for a relative error).
std::string metric_unit(const std::string& metric) {
  const MeasureSpec* m = find_measurement(metric);
  return m ? m->unit : "";
}
std::string error_unit(const std::string& metric) {
  for (const auto& m : convergence_metrics())
    if (metric == m.key) return m.relative ? "1" : metric_unit(metric);
  return "";
}

/// error_vs_runtime.csv, noise.csv and runs.csv. Mixed-unit columns (a setting's value, a metric's value,
/// an error) have a unit column beside them; flags are 1/0 (empty: not known).
void write_convergence_csvs(const std::string& dir, const std::vector<ConvergenceRun>& runs, const std::vector<ConvergenceError>& errors,
                            const std::vector<std::string>& engines) {
  // error_vs_runtime.csv: the columns.
  {
    std::ostringstream o;
    o << "engine,setting,value,wall_s,metric,value_measured,error,value_unit,value_measured_unit,error_unit\n";
    for (const auto& e : errors)
      o << e.engine << "," << e.knob << "," << fmt("%.9g", e.value) << "," << fmt("%.4g", e.wall_s) << "," << e.metric << ","
        << fmt("%.6g", e.measured) << "," << fmt("%.4g", e.error) << "," << setting_unit(e.engine, e.knob) << "," << metric_unit(e.metric) << ","
        << error_unit(e.metric) << "\n";
    write_file_atomic(join_path(dir, "error_vs_runtime.csv"), o.str());
  }
  // noise.csv: the sampling error beside each error (same rows), so a difference can be told from noise.
  {
    std::ostringstream o;
    o << "engine,setting,value,metric,error,noise,within_2_noise,value_unit,error_unit,verdict,error_lo,error_hi,noise_known\n";
    for (const auto& e : errors) {
      const Equivalence& j = e.judged;
      const bool judged = j.verdict != Verdict::Info;
      o << e.engine << "," << e.knob << "," << fmt("%.9g", e.value) << "," << e.metric << "," << fmt("%.4g", e.error) << "," << fmt("%.4g", e.noise)
        << "," << (std::isfinite(e.noise) ? (e.error <= 2 * e.noise ? "1" : "0") : "") << "," << setting_unit(e.engine, e.knob) << ","
        << error_unit(e.metric) << "," << verdict_name(j.verdict) << "," << (std::isfinite(j.lo) ? fmt("%.4g", j.lo) : "") << ","
        << (std::isfinite(j.hi) ? fmt("%.4g", j.hi) : "") << "," << (judged ? (j.noise_known() ? "1" : "0") : "") << "\n";
    }
    write_file_atomic(join_path(dir, "noise.csv"), o.str());
  }
  // runs.csv: one row per run, with what each estimate rests on and the normalised error.
  {
    std::ostringstream o;
    o << "engine,setting,value,value_unit,dt_s,wall_s,steps,revolutions,power_blocks,flights,normalised_error,pareto,failed,verdict\n";
    for (const auto& e : engines) {
      const auto front = pareto_front(runs, errors, e);
      for (size_t i = 0; i < runs.size(); ++i) {
        const auto& r = runs[i];
        if (r.setting.engine != e) continue;
        const bool on = std::find(front.begin(), front.end(), i) != front.end();
        o << e << "," << r.setting.knob << "," << fmt("%.9g", r.setting.value) << "," << setting_unit(e, r.setting.knob) << ","
          << fmt("%.6g", r.summary.number("dt_s")) << "," << fmt("%.4g", r.wall_s) << "," << fmt("%.0f", r.summary.number("steps")) << ","
          << fmt("%.3g", r.summary.number("revolutions")) << "," << fmt("%.0f", r.summary.number("power_blocks")) << ","
          << fmt("%.0f", r.summary.number("flights")) << "," << fmt("%.4g", normalised_error(errors, e, r.setting.knob, r.setting.value)) << ","
          << (on ? 1 : 0) << "," << (r.summary.flag("failed") ? 1 : 0) << ","
          << verdict_name(convergence_verdict(errors, e, r.setting.knob, r.setting.value)) << "\n";
      }
    }
    write_file_atomic(join_path(dir, "runs.csv"), o.str());
  }
}

/// The mark of a judged metric in report.md's table: none for a pass (or a metric not judged).
std::string verdict_tag(Verdict v) {
  if (v == Verdict::Fail) return " FAIL";
  if (v == Verdict::NotResolved) return " (n/r)";
  return "";
}

/// What the reference check's verdict says of the reference.
const char* converged_words(Verdict v) {
  if (v == Verdict::Pass) return "the reference is converged to within the acceptance.";
  if (v == Verdict::NotResolved)
    return "not resolved: no metric is beyond the acceptance, but one's 95 % interval straddles it; longer runs (--duration) may tell.";
  return "NOT converged to within the acceptance.";
}

/// report.md: per engine, the reference, whether it is converged, each run's errors and the cheapest setting.
std::string write_convergence_markdown(const std::string& dir, const std::vector<ConvergenceRun>& runs, const std::vector<ConvergenceError>& errors,
                                       const std::vector<std::string>& engines, const std::string& scene_name, const std::string& reference_engine) {
  // Report.
  std::ostringstream md;
  md << "# Error against run time: " << scene_name << "\n\n"
     << "Error of each run against its engine's reference run (the finest setting of every knob together). Power and impact "
        "speed as a fraction of the reference, angles in degrees. Acceptance: power within 5 %, shoulder, toe, detachment and "
        "theta_B within 3 deg, judged as an equivalence test: a metric passes when its error's 95 % interval (error ± 1.96 noise) "
        "lies within the acceptance, fails (FAIL) when it lies beyond it, and is not resolved (n/r) when it straddles it; a run "
        "passes when every judged metric passes. `noise` is the combined sampling error of the run and the reference (power: "
        "standard error of quarter-revolution block means; medians: 1.2533 sigma / sqrt(flights), sigma = IQR / 1.349). Shoulder "
        "and toe carry no noise estimate: they are judged on their error alone. Longer runs (--duration) narrow the intervals.\n\n";
  for (const auto& e : engines) {
    const ConvergenceRun *ref = nullptr, *chk = nullptr;
    const std::string& re = reference_engine.empty() ? e : reference_engine;
    for (const auto& r : runs)
      if (r.setting.engine == re) {
        if (r.setting.knob == "reference") ref = &r;
        if (r.setting.knob == "reference_check") chk = &r;
      }
    md << "## " << e << "\n\n";
    if (re != e) {
      md << "Judged against the " << re << " engine's reference (--reference-engine " << re << "), not against a run of its own: "
         << "its own finest setting is not a converged reference (docs/accuracy.md).\n";
      chk = nullptr;
    }
    if (ref)
      md << "Reference: " << (re != e ? re + " " : "") <<
          [&] {
            std::string t;
            for (const auto& s : ref->setting.sets) t += (t.empty() ? "" : ", ") + s;
            return t;
          }()
         << " (dt " << fmt("%.4g", ref->summary.number("dt_s")) << " s, " << fmt("%.3g", ref->summary.number("revolutions")) << " revolutions, "
         << fmt("%.0f", ref->summary.number("flights")) << " flights, " << fmt("%.1f", ref->wall_s) << " s wall)"
         << (run_ok(*ref) ? "" : " — the reference run FAILED; errors are not defined") << ".\n";
    if (chk) {
      const double n = normalised_error(errors, e, "reference_check", chk->setting.value);
      md << "Converged? The run one notch coarser in every knob differs from it by " << fmt("%.2f", n)
         << " of the tolerance (worst metric): " << converged_words(convergence_verdict(errors, e, "reference_check", chk->setting.value)) << "\n";
    }
    md << "\n| setting | value | dt s | wall s | power err | shoulder err | toe err | detach err | theta_B err | impact err | worst/tol | verdict |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    const ConvergenceRun* cheapest = nullptr;
    int unresolved = 0;
    for (const auto& r : runs) {
      if (r.setting.engine != e) continue;
      md << "| " << r.setting.knob << " | " << fmt("%.4g", r.setting.value) << " | " << fmt("%.4g", r.summary.number("dt_s")) << " | "
         << fmt("%.1f", r.wall_s);
      for (const auto& m : convergence_metrics())
        for (const auto& x : errors)
          if (x.engine == e && x.knob == r.setting.knob && x.value == r.setting.value && x.metric == m.key)
            md << " | " << (m.relative ? fmt("%.3f", x.error) : fmt("%.2f", x.error))
               << (std::isfinite(x.noise) ? " ± " + fmt(m.relative ? "%.3f" : "%.2f", x.noise) : "") << verdict_tag(x.judged.verdict);
      const double n = normalised_error(errors, e, r.setting.knob, r.setting.value);
      md << " | " << (r.summary.flag("failed") ? "failed: " + r.summary.text("failure", "health check").substr(0, 60) : fmt("%.2f", n)) << " | "
         << verdict_name(convergence_verdict(errors, e, r.setting.knob, r.setting.value)) << " |\n";
      if (r.setting.knob != "reference" && meets_tolerance(errors, e, r.setting.knob, r.setting.value) && (!cheapest || r.wall_s < cheapest->wall_s))
        cheapest = &r;
      unresolved += r.setting.knob != "reference" && convergence_verdict(errors, e, r.setting.knob, r.setting.value) == Verdict::NotResolved;
    }
    md << "\nCheapest setting within the acceptance (every judged metric passes, resolved): ";
    if (cheapest) {
      std::string t;
      for (const auto& s : cheapest->setting.sets) t += (t.empty() ? "" : ", ") + s;
      md << (t.empty() ? "the engine's defaults" : t) << " (" << fmt("%.1f", cheapest->wall_s) << " s wall"
         << (cheapest->setting.is_default ? ", the default" : "") << ").\n\n";
    } else {
      md << "none of the swept settings"
         << (unresolved ? " (" + std::to_string(unresolved) + " not resolved: longer runs, --duration, may tell)" : "") << ".\n\n";
    }
  }
  write_file_atomic(join_path(dir, "report.md"), md.str());
  return md.str();
}

/// error_vs_runtime.png: worst normalised error against wall time, log-log, with each engine's Pareto front.
void plot_convergence(const std::string& dir, const std::vector<ConvergenceRun>& runs, const std::vector<ConvergenceError>& errors,
                      const std::vector<std::string>& engines, const std::string& scene_name) {
  std::ostringstream data;
  int points = 0;
  for (const auto& e : engines) {
    data << "# " << e << " runs: wall_s normalised_error\n";
    for (const auto& r : runs)
      if (r.setting.engine == e && r.setting.knob != "reference") {
        const double n = normalised_error(errors, e, r.setting.knob, r.setting.value);
        if (!std::isfinite(n)) continue;
        ++points;
        data << fmt("%.6g", r.wall_s) << " " << fmt("%.6g", std::max(n, 1e-3)) << " \"" << r.setting.knob
             << (r.setting.knob == "default" || r.setting.knob == "reference_check" ? "" : "=" + fmt("%.4g", r.setting.value)) << "\"\n";
      }
    data << "\n\n# " << e << " Pareto front\n";
    for (size_t i : pareto_front(runs, errors, e))
      data << fmt("%.6g", runs[i].wall_s) << " "
           << fmt("%.6g", std::max(normalised_error(errors, e, runs[i].setting.knob, runs[i].setting.value), 1e-3)) << " front\n";
    data << "\n\n";
  }
  write_file_atomic(join_path(dir, "error_vs_runtime.dat"), data.str());
  if (points == 0) {
    // A short sweep whose reference saw no flight has no theta_B error, so no run has a worst error: gnuplot
    // would refuse the empty plot and fail the whole sweep after its runs had finished.
    std::cerr << "millsim: error_vs_runtime.png skipped: no run has a finite worst error (a metric the runs could not measure, "
                 "see error_vs_runtime.csv)\n";
    return;
  }
  std::ostringstream gp;
  gp << gnuplot_png_terminal(1000, 650) << "set output outfile\nset termoption noenhanced\nset logscale xy\nset grid\nset key top right box opaque\n"
     << "set yrange [0.05:*]\nset offsets graph 0.1, graph 0.1, graph 0.1, graph 0.1\n"
     << "set title 'Error against run time: " << scene_name << " (worst error / tolerance; 1 = acceptance)'\n"
     << "set xlabel 'wall time of the run (s)'\nset ylabel 'worst error / tolerance'\nset arrow from graph 0, first 1 to graph 1, first 1 nohead dt "
        "2\n"
     << "plot ";
  for (size_t k = 0; k < engines.size(); ++k)
    gp << (k ? ", " : "") << "'error_vs_runtime.dat' index " << 2 * k << " with points pt " << 7 + 2 * k << " ps 1.5 title '" << engines[k]
       << " runs', '' index " << 2 * k << " using 1:2:3 with labels offset 0,1 font ',8' notitle, '' index " << 2 * k + 1
       << " using 1:2 with lines lw 2 title '" << engines[k] << " Pareto front'";
  gp << "\n";
  run_gnuplot(dir, "error_vs_runtime.png", gp.str());
}

}  // namespace

std::string write_convergence_outputs(const std::string& dir, const std::string& scene_name, const std::vector<ConvergenceRun>& runs,
                                      const std::string& reference_engine) {
  const auto errors = convergence_errors(runs, reference_engine);
  std::set<std::string> engines_seen;
  std::vector<std::string> engines;
  for (const auto& r : runs)
    if (engines_seen.insert(r.setting.engine).second) engines.push_back(r.setting.engine);

  write_convergence_csvs(dir, runs, errors, engines);
  const std::string report = write_convergence_markdown(dir, runs, errors, engines, scene_name, reference_engine);
  if (gnuplot_available()) plot_convergence(dir, runs, errors, engines, scene_name);
  return report;
}

}  // namespace millsim
