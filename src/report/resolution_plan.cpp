#include "report/resolution_plan.h"

#include <cmath>
#include <sstream>

#include "util/format.h"
#include "util/stats.h"

namespace millsim {
namespace {
std::string fmt(const char* f, double v) { return format_number(f, v, "nan"); }
}  // namespace

ResolutionPlan plan_resolution(const std::vector<StudyCase>& cases) {
  ResolutionPlan p;
  const LinearFit fit = theta_b_fit(cases);
  if (cases.size() < 2 || !fit.ok) return p;
  p.ok = true;
  p.slope = fit.b;
  p.slope_se = fit.slope_se_unscaled();
  p.slope_se_lack_of_fit = fit.slope_se();
  p.chi2_per_dof = fit.chi2_per_dof();
  p.factor = std::pow(p.slope_se / kTargetSlopeSe, 2);
  for (const auto& c : cases) {
    const Measurements& s = c.summary;
    ResolutionPlan::Fill f;
    f.fill_pct = c.fill_pct;
    f.flights_now = long(s.has("flights_landing") ? s.count("flights_landing") : s.count("flights"));
    f.flights_needed = p.factor * double(f.flights_now);
    f.window_now_s = s.number("statistics_window_s");
    const double startup = c.scene.run.startup_s, settle = c.scene.run.bed.empty() ? c.scene.run.settle_s : 0.0;
    f.rotation_needed_s = startup + p.factor * f.window_now_s;
    f.revolutions_needed = p.factor * f.window_now_s * c.scene.mill.speed_rad_s / (2 * M_PI);
    f.wall_needed_s = s.number("wall_s_per_simulated_s") * (settle + f.rotation_needed_s);
    p.wall_total_s += f.wall_needed_s;
    p.fills.push_back(f);
  }
  return p;
}

std::string resolution_plan_markdown(const ResolutionPlan& p, int jobs) {
  std::ostringstream md;
  if (!p.ok) {
    md << "Not estimated: it needs two fill levels or more with landing flights and their standard errors.\n";
    return md.str();
  }
  const bool reached = p.factor <= 1;
  md << "The weighted slope of theta_B against fill is " << fmt("%.2f", p.slope) << " ± " << fmt("%.2f", p.slope_se)
     << " deg per % here from the points' own errors";
  if (std::isfinite(p.chi2_per_dof))
    md << " (± " << fmt("%.2f", p.slope_se_lack_of_fit) << " with lack of fit, chi2/dof " << fmt("%.1f", p.chi2_per_dof) << ")";
  md << ". The plan below prices the sampling error, which longer runs shrink";
  if (std::isfinite(p.chi2_per_dof) && p.chi2_per_dof > 1)
    md << "; the points scatter about a straight line more than their errors allow, and that part of the error stays however long the runs are "
          "(the fill levels' values are not on one line)";
  md << ". ";
  if (reached)
    md << "These runs reach the standard error of " << fmt("%.1f", kTargetSlopeSe) << " deg per % aimed at (a third of the theory's slope); "
       << fmt("%.1f", p.factor) << " times their statistics would, with the same slice and seed, each run rotating for";
  else
    md << "A standard error of " << fmt("%.1f", kTargetSlopeSe) << " deg per % (a third of the theory's slope) needs " << fmt("%.1f", p.factor)
       << " times the statistics of these runs: with the same slice and seed, each run rotating for";
  md << ":\n\n| fill % | landing flights now | needed | run.duration_s needed, s | revolutions of statistics | wall s at this run's rate |\n"
        "|---|---|---|---|---|---|\n";
  for (const auto& f : p.fills)
    md << "| " << fmt("%g", f.fill_pct) << " | " << f.flights_now << " | " << fmt("%.0f", f.flights_needed) << " | " << fmt("%.1f", f.rotation_needed_s)
       << " | " << fmt("%.1f", f.revolutions_needed) << " | " << fmt("%.0f", f.wall_needed_s) << " |\n";
  md << "\nIn all about " << fmt("%.0f", p.wall_total_s / 60) << " minutes of run time, " << fmt("%.0f", p.wall_total_s / 60 / std::max(1, jobs))
     << " on this machine with " << jobs << " runs in parallel (each run's rate measured with that many beside it).";
  if (reached) {
    md << " `millsim study --fidelity resolved` is such a study.\n";
    return md.str();
  }
  md << " The same statistics come from a "
     << fmt("%.1f", p.factor) << "x longer slice (flights grow with the slice length; the cost per simulated second too) or from "
     << fmt("%.0f", std::ceil(p.factor)) << " seeds per fill level run side by side. `millsim study --fidelity resolved` is such a study.\n";
  return md.str();
}

}  // namespace millsim
