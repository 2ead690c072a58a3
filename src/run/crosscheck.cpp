#include "run/crosscheck.h"

#include "scene/shell_angle.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "observe/measurement_catalogue.h"

namespace millsim {

const char* const kCrosscheckCsvHeader =
    "metric,unit,bullet,dem,abs_diff,rel_diff,rule,tolerance,tolerance_unit,pass,verdict,noise,diff_lo,diff_hi,noise_known";

const std::vector<CrosscheckMetric>& crosscheck_metrics() {
  // Tolerances: the engines share the geometry, the charge and the coefficients, but not the contact law
  // (Bullet: rigid constraints solved by projected Gauss-Seidel; DEM: linear springs and dashpots with a
  // finite contact time). Their difference is a model difference, so the bounds are those at which a
  // result would change the paper's conclusions: the fill-level signal in theta_B is about 5 deg from
  // 0 % to 15 % (Table 1), so angles that carry it agree within 3 deg; profile angles, which the
  // thresholds of the profile make coarser, within 5 deg; power and speeds within 10 % (a chosen band:
  // twice the 5 % by which `millsim convergence` lets a setting move the power of one engine).
  static const std::vector<CrosscheckMetric> m = {
      {"power_W_per_m", "power_W_per_m", CrosscheckRule::Relative, 0.10, "model difference allowed: 10 %"},
      {"torque_balance_rel_error", "torque_balance_rel_error", CrosscheckRule::EachBelow, 0.02, "each engine's own balance, as the run acceptance"},
      {"shoulder_deg", "shoulder_deg", CrosscheckRule::Absolute, 5.0, "profile angle: 5 deg"},
      {"toe_deg", "toe_deg", CrosscheckRule::Absolute, 5.0, "profile angle: 5 deg"},
      {"com_angle_deg", "com_angle_deg", CrosscheckRule::Absolute, 3.0, "carries the charge's lift: 3 deg"},
      {"detach_theta_median_deg", "detach_theta_median_deg", CrosscheckRule::Absolute, 5.0, "detachment: 5 deg"},
      {"theta_B_median_deg", "theta_B_median_deg", CrosscheckRule::Absolute, 3.0, "the paper's signal: 3 deg"},
      {"impact_speed_median_m_s", "impact_speed_median_m_s", CrosscheckRule::Relative, 0.10, "10 %"},
      {"cataracting_ball_fraction", "cataracting_ball_fraction", CrosscheckRule::Absolute, 0.05, "share of balls above the axis in flight: 0.05"},
      {"wall_s", "wall_s", CrosscheckRule::Info, 0.0, "cost, not judged"},
  };
  return m;
}

namespace {

std::string fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

/// A CSV cell: the number, or empty when it is not known.
std::string cell(double v) { return std::isfinite(v) ? fmt(v) : ""; }

/// Whether the rule judges the difference of the two values (relative or absolute).
bool judges_difference(const CrosscheckRow& r) { return r.rule == "relative" || r.rule == "absolute"; }

}  // namespace

std::vector<CrosscheckRow> compare_summaries(const Measurements& bullet, const Measurements& dem) {
  std::vector<CrosscheckRow> rows;
  for (const auto& m : crosscheck_metrics()) {
    CrosscheckRow r;
    r.metric = m.metric;
    r.bullet = bullet.number(m.key);
    r.dem = dem.number(m.key);
    // Shell angles (deg) are compared round the circle (a toe at 2 deg is 8 deg from one at 354 deg).
    const std::string key = m.key;
    const bool angle = key.size() > 4 && key.compare(key.size() - 4, 4, "_deg") == 0;
    r.abs_diff = angle ? shell_angle_gap_deg(r.bullet, r.dem) : std::abs(r.bullet - r.dem);
    if (!std::isfinite(r.bullet) || !std::isfinite(r.dem)) r.abs_diff = std::numeric_limits<double>::quiet_NaN();
    const double mean = 0.5 * std::abs(r.bullet + r.dem);
    r.rel_diff = mean > 0 ? r.abs_diff / mean : (r.abs_diff == 0 ? 0.0 : std::numeric_limits<double>::infinity());
    const bool have = std::isfinite(r.bullet) && std::isfinite(r.dem);
    const double se_b = bullet.se(m.key), se_d = dem.se(m.key);
    r.noise = std::sqrt(se_b * se_b + se_d * se_d);
    const MeasureSpec* spec = find_measurement(m.key);
    r.unit = spec ? spec->unit : "";
    r.tolerance_value = m.tolerance;
    r.tolerance_unit = m.rule == CrosscheckRule::Relative ? "1" : (m.rule == CrosscheckRule::Info ? "" : r.unit);
    switch (m.rule) {
      case CrosscheckRule::Relative:
        r.rule = "relative";
        r.tolerance = "rel " + fmt(m.tolerance);
        // The standard error on the difference's scale: divided by |mean| as the difference is.
        r.judged = judge_equivalence(have ? r.rel_diff : NAN, mean > 0 ? r.noise / mean : NAN, m.tolerance);
        break;
      case CrosscheckRule::Absolute:
        r.rule = "absolute";
        r.tolerance = "abs " + fmt(m.tolerance);
        r.judged = judge_equivalence(have ? r.abs_diff : NAN, r.noise, m.tolerance);
        break;
      case CrosscheckRule::EachBelow:
        r.rule = "each_below";
        r.tolerance = "each <= " + fmt(m.tolerance);
        r.judged.verdict =
            !have ? Verdict::Missing : (std::abs(r.bullet) <= m.tolerance && std::abs(r.dem) <= m.tolerance ? Verdict::Pass : Verdict::Fail);
        break;
      case CrosscheckRule::Info:
        r.rule = "info";
        r.tolerance.assign(1, '-');  // (not = "-": GCC 12 warns a false -Wrestrict on it here)
        r.tolerance_value = NAN;
        r.judged.verdict = Verdict::Info;
        break;
    }
    rows.push_back(r);
  }
  return rows;
}

std::string crosscheck_csv(const std::vector<CrosscheckRow>& rows) {
  std::ostringstream o;
  o << kCrosscheckCsvHeader << "\n";
  for (const auto& r : rows) {
    const Verdict v = r.judged.verdict;
    o << r.metric << "," << r.unit << "," << fmt(r.bullet) << "," << fmt(r.dem) << "," << fmt(r.abs_diff) << "," << fmt(r.rel_diff) << "," << r.rule
      << "," << cell(r.tolerance_value) << "," << r.tolerance_unit << "," << (v == Verdict::Info ? "" : (v == Verdict::Pass ? "1" : "0")) << ","
      << verdict_name(v) << "," << cell(r.noise) << "," << cell(r.judged.lo) << "," << cell(r.judged.hi) << ","
      << (judges_difference(r) ? (r.judged.noise_known() ? "1" : "0") : "") << "\n";
  }
  return o.str();
}

std::string crosscheck_table(const std::vector<CrosscheckRow>& rows) {
  std::ostringstream o;
  char b[256];
  std::snprintf(b, sizeof b, "%-26s %12s %12s %10s %9s %-12s %-12s %s\n", "metric", "bullet", "dem", "abs_diff", "rel_diff", "tolerance", "verdict",
                "95 % interval of the difference, in the tolerance's unit (its standard error)");
  o << b;
  for (const auto& r : rows) {
    const Equivalence& j = r.judged;
    char interval[96] = "-";
    if (judges_difference(r) && j.noise_known())
      std::snprintf(interval, sizeof interval, "[%.3g, %.3g] (se %.3g)", j.lo, j.hi, j.se);
    else if (judges_difference(r) && j.verdict != Verdict::Missing)
      std::snprintf(interval, sizeof interval, "noise unknown: judged on the difference alone");
    std::snprintf(b, sizeof b, "%-26s %12.5g %12.5g %10.3g %9.3g %-12s %-12s %s\n", r.metric.c_str(), r.bullet, r.dem, r.abs_diff, r.rel_diff,
                  r.tolerance.c_str(), verdict_name(j.verdict), interval);
    o << b;
  }
  o << "(pass: the difference's 95 % interval, |diff| ± 1.96 standard errors, lies within the tolerance; fail: it lies beyond it;\n"
       " not_resolved: it straddles the tolerance, so longer runs may tell (--extend-until-resolved); missing: an engine gave no value)\n";
  return o.str();
}

int crosscheck_failures(const std::vector<CrosscheckRow>& rows) {
  int n = 0;
  for (const auto& r : rows) n += r.judged.verdict == Verdict::Fail || r.judged.verdict == Verdict::Missing;
  return n;
}

int crosscheck_unresolved(const std::vector<CrosscheckRow>& rows) {
  int n = 0;
  for (const auto& r : rows) n += r.judged.verdict == Verdict::NotResolved;
  return n;
}

double extended_duration_s(const std::vector<CrosscheckRow>& rows, double startup_s, double duration_s, double max_s) {
  // At least twice the statistics: a smaller step would mostly repeat the window already run.
  double factor = 2;
  for (const auto& r : rows) {
    const double f = resolving_factor(r.judged);  // NaN for a row that is resolved
    if (f > factor) factor = f;
  }
  const double window = std::max(0.0, duration_s - startup_s);
  return std::isfinite(factor) && window > 0 ? std::min(max_s, startup_s + window * factor) : max_s;
}

}  // namespace millsim
