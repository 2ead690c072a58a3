#include "report/paper_claims.h"

#include <cmath>
#include <functional>
#include <sstream>

#include "scene/shell_angle.h"
#include "theory/empirical_power.h"
#include "util/format.h"
#include "util/stats.h"

namespace millsim {
namespace {

const char* const kHolds = "holds";
const char* const kFails = "does not hold";
const char* const kOpen = "not resolved";

std::string fmt(const char* f, double v) { return format_number(f, v, "nan"); }

/// One fill level's value of a claim: simulated, its standard error, the theory's.
struct Point {
  double sim = NAN, se = NAN, theory = NAN;
};

/// How a claim is judged from the difference d = simulated - theory and its standard error s.
enum class Test { Greater, Less, Within };

/// The verdict of one point: Greater: d > 0 beyond 2 s; Less: d < 0 beyond 2 s; Within: |d| <= tol
/// (holds when |d| + 2 s <= tol, fails when |d| - 2 s > tol; a negative tol is a fraction of the theory's
/// value). A missing standard error counts as 0.
const char* judge(Test t, const Point& p, double tol) {
  const double d = p.sim - p.theory, s = std::isfinite(p.se) ? p.se : 0.0;
  if (tol < 0) tol = -tol * std::abs(p.theory);
  if (!std::isfinite(d)) return kOpen;
  switch (t) {
    case Test::Greater:
      return d - 2 * s > 0 ? kHolds : d + 2 * s < 0 ? kFails : kOpen;
    case Test::Less:
      return d + 2 * s < 0 ? kHolds : d - 2 * s > 0 ? kFails : kOpen;
    case Test::Within:
      return std::abs(d) + 2 * s <= tol ? kHolds : std::abs(d) - 2 * s > tol ? kFails : kOpen;
  }
  return kOpen;
}

double pair_se(const Measurements& s, const char* iqr_name, int i) {
  const double n = double(s.has("flights_landing") ? s.count("flights_landing") : s.count("flights"));
  return s.has(iqr_name) ? median_se(std::abs(s.pair(iqr_name, i)), n) : NAN;
}

}  // namespace

std::vector<PaperClaim> paper_claims(const std::vector<StudyCase>& cases) {
  std::vector<PaperClaim> out;
  const double deg = M_PI / 180;
  const auto add = [&](const std::string& claim, const std::string& unit, Test t, double tol, const std::string& note,
                       const std::function<Point(const StudyCase&)>& point) {
    for (const auto& c : cases) {
      const Point p = point(c);
      out.push_back({claim, fmt("%g", c.fill_pct) + " %", p.sim, p.se, p.theory, unit, judge(t, p, tol), note});
    }
  };
  // The regime: categorical.
  for (const auto& c : cases) {
    const std::string regime = c.summary.text("regime");
    out.push_back({"the outer balls cataract", fmt("%g", c.fill_pct) + " %", c.summary.number("cataracting_ball_fraction"), NAN, NAN,
                   "fraction of balls", regime == "cataracting" ? kHolds : kFails, "regime '" + regime + "' from the charge profile"});
  }
  add("the detachment agrees with the theory (Davis)", "deg", Test::Within, 5.0, "median detachment angle of the outermost balls within 5 deg",
      [](const StudyCase& c) {
        return Point{c.summary.number("detach_theta_median_deg"), c.summary.se("detach_theta_median_deg"), c.theory.detach_theta_deg};
      });
  add("the detachment velocity v_y is larger than the theory's", "m/s", Test::Greater, 0,
      "|v_y| of the median detachment velocity; its SE taken as that of the median detachment speed", [](const StudyCase& c) {
        return Point{std::abs(c.summary.pair("vG_median_m_s", 0)), c.summary.se("detach_speed_median_m_s"), std::abs(c.theory.vG.x())};
      });
  add("|y| of the detachment point G is smaller than the theory's", "m", Test::Less, 0,
      "median |G_y|; SE from the detachment angle's, R |cos theta| SE", [&](const StudyCase& c) {
        const double th = c.summary.number("detach_theta_median_deg");
        return Point{std::abs(c.summary.pair("G_median_m", 0)), c.scene.mill.radius_m * std::abs(std::cos(th * deg)) * c.summary.se("detach_theta_median_deg") * deg,
                     std::abs(c.theory.G.x())};
      });
  add("the flight (detachment to D) is shorter than the theory's", "s", Test::Less, 0, "median flight time of the landing flights",
      [](const StudyCase& c) { return Point{c.summary.number("flight_time_median_s"), c.summary.se("flight_time_median_s"), c.theory.flight_time_s}; });
  add("|z| of the collision point D is larger than the theory's (a lower bed)", "m", Test::Greater, 0, "median |D_z|; SE from its IQR",
      [](const StudyCase& c) { return Point{std::abs(c.summary.pair("D_median_m", 1)), pair_se(c.summary, "D_iqr_m", 1), std::abs(c.theory.D.y())}; });
  add("|y| of the collision point D is larger than the theory's", "m", Test::Greater, 0, "median |D_y|; SE from its IQR",
      [](const StudyCase& c) { return Point{std::abs(c.summary.pair("D_median_m", 0)), pair_se(c.summary, "D_iqr_m", 0), std::abs(c.theory.D.x())}; });
  add("|D_y| rises more over the theory's than |D_z| does", "1", Test::Greater, 0,
      "|D_y| / |D_y theory| against |D_z| / |D_z theory| (simulated: the first, theory column: the second)", [](const StudyCase& c) {
        const double ry = std::abs(c.summary.pair("D_median_m", 0)) / std::abs(c.theory.D.x());
        const double rz = std::abs(c.summary.pair("D_median_m", 1)) / std::abs(c.theory.D.y());
        const double sy = pair_se(c.summary, "D_iqr_m", 0) / std::abs(c.theory.D.x()), sz = pair_se(c.summary, "D_iqr_m", 1) / std::abs(c.theory.D.y());
        return Point{ry, std::hypot(sy, sz), rz};
      });
  add("y of the shell point B is larger than the theory's", "m", Test::Greater, 0, "median B_y; SE from theta_B's, R |cos theta_B| SE",
      [&](const StudyCase& c) {
        const double th = c.summary.number("theta_B_median_deg");
        return Point{c.summary.pair("B_median_m", 0), c.scene.mill.radius_m * std::abs(std::cos(th * deg)) * c.summary.se("theta_B_median_deg") * deg,
                     c.theory.B.x()};
      });
  add("|z| of the shell point B is smaller than the theory's", "m", Test::Less, 0, "median |B_z|; SE from theta_B's, R |sin theta_B| SE",
      [&](const StudyCase& c) {
        const double th = c.summary.number("theta_B_median_deg");
        return Point{std::abs(c.summary.pair("B_median_m", 1)), c.scene.mill.radius_m * std::abs(std::sin(th * deg)) * c.summary.se("theta_B_median_deg") * deg,
                     std::abs(c.theory.B.y())};
      });
  add("theta of B lies below the theory's", "deg", Test::Less, 0, "median theta_B of the landing flights",
      [](const StudyCase& c) {
        return Point{study_number(c, "theta_B_median_deg"), c.summary.se("theta_B_median_deg"), shell_theta_unwrapped_deg(c.theory.theta_deg)};
      });
  add("the power matches the measured power (Bond's formula stands for the lost Table 3)", "kW", Test::Within, -0.25,
      "full-mill power within 25 % of Bond's", [](const StudyCase& c) {
        return Point{c.summary.number("power_kW_full_mill"), c.summary.se("power_kW_full_mill"), bond_power_kW(c.scene)};
      });

  add("theta of B lies below the theory's, toe-side landings (the paper's B)", "deg", Test::Less, 0,
      "median theta_B of the landings before C (report: B by landing class)", [](const StudyCase& c) {
        const LandingClassStats& t = c.landings.classes[size_t(LandingClass::Toe)];
        return Point{t.count ? t.median_deg : NAN, t.median_se_deg, shell_theta_unwrapped_deg(c.theory.theta_deg)};
      });

  // The trend: the weighted slope of theta_B against fill, over all landings and over the toe-side ones (the
  // paper's B), judged on its error with lack of fit; the points' own errors alone are stated in the note.
  const auto trend = [&](const std::string& claim, const LinearFit& fit, const std::string& what) {
    PaperClaim t{claim, "all", NAN, NAN, theory_theta_slope(cases), "deg per % fill", kOpen, ""};
    if (cases.size() < 2 || !fit.ok) {
      t.note = "needs two fill levels or more with " + what;
    } else {
      t.simulated = fit.b;
      t.se = fit.slope_se();
      t.verdict = t.simulated + 2 * t.se < 0 ? kHolds : t.simulated - 2 * t.se > 0 ? kFails : kOpen;
      t.note = "weighted least-squares slope of the median " + what + "; SE with lack of fit" +
               (fit.n > 2 ? " (chi2/dof " + fmt("%.1f", fit.chi2_per_dof()) + "; from the points' own errors alone " + fmt("%.2f", fit.slope_se_unscaled()) + ")"
                          : std::string(" (two points: not judged)"));
    }
    out.push_back(t);
  };
  trend("theta of B falls as the fill level rises", theta_b_fit(cases), "theta_B of all landings");
  trend("theta of B falls as the fill level rises, toe-side landings (the paper's B)", theta_b_toe_fit(cases), "theta_B of the toe-side landings");
  return out;
}

std::string paper_claims_markdown(const std::vector<PaperClaim>& claims) {
  const auto cell = [](std::string t) {  // a '|' would end the table cell
    for (size_t at = 0; (at = t.find('|', at)) != std::string::npos; at += 2) t.insert(at, "\\");
    return t;
  };
  std::ostringstream md;
  md << "| the paper says | fill | simulated ± SE | theory | unit | verdict | judged by |\n|---|---|---|---|---|---|---|\n";
  for (const auto& c : claims) {
    const char* f = c.unit == "m" || c.unit == "m/s" || c.unit == "1" || c.unit == "fraction of balls" ? "%.3f" : c.unit == "s" ? "%.3f" : "%.2f";
    // An angle (unit deg: theta_B, the detachment) printed in [0, 360) as every table prints it; its SE as it is.
    const auto value = [&](double v) { return c.unit == "deg" ? theta_text(v, 2) : fmt(f, v); };
    md << "| " << cell(c.claim) << " | " << c.where << " | " << value(c.simulated) << (std::isfinite(c.se) ? " ± " + fmt(f, c.se) : std::string()) << " | "
       << (std::isfinite(c.theory) ? value(c.theory) : std::string("-")) << " | " << c.unit << " | " << c.verdict << " | " << cell(c.note) << " |\n";
  }
  md << "\nA verdict is \"holds\" or \"does not hold\" only when the difference from the theory (or from the tolerance) is clear at two "
        "standard errors; otherwise \"not resolved\".\n";
  return md.str();
}

}  // namespace millsim
