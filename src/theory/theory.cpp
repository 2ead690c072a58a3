#include "theory/theory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "util/format.h"

namespace millsim {

const char* rounding_name(CosAlphaRounding r) { return r == CosAlphaRounding::Exact ? "exact" : "paper"; }

double detachment_cos_alpha(double omega, double R, double g, CosAlphaRounding r) {
  double c = omega * omega * R / g;
  if (r == CosAlphaRounding::Paper) c = std::round(c * 100.0) / 100.0;
  return std::clamp(c, -1.0, 1.0);
}

TheoryPoint theory_at_fill(const Scene& s, double fill, CosAlphaRounding rounding) {
  TheoryPoint p;
  const double R = s.mill.radius_m;
  const double w = s.mill.speed_rad_s;
  const double g = s.run.gravity_m_s2;
  p.fill_pct = 100.0 * fill;
  p.bed = static_bed_at_fill(s, fill);

  // Detachment point G: alpha from the upward vertical, on the lifting (-y) side.
  p.cos_alpha = detachment_cos_alpha(w, R, g, rounding);
  const double sin_a = std::sqrt(1.0 - p.cos_alpha * p.cos_alpha);
  p.alpha_deg = std::acos(p.cos_alpha) * 180.0 / std::numbers::pi;
  p.detach_theta_deg = 180.0 - p.alpha_deg;
  p.G = {-R * sin_a, R * p.cos_alpha};
  // Launch velocity omega R along the shell's direction of motion there (towards +y, upwards).
  p.vG = {w * R * p.cos_alpha, w * R * sin_a};

  // Eq. (8), the parabola z(t) = zG + vz t - g t^2 / 2, meets Eq. (9), the bed surface z = h - R.
  // The paper rounds its intermediate values to 0.01 (cos alpha, the bed surface, D): that is what
  // reproduces its printed 15 % row, D = (0.35, -0.65), B = (0.83, -1.54), angle BOC = 28.3 deg.
  auto paper_round = [&](double v) { return rounding == CosAlphaRounding::Paper ? std::round(v * 100.0) / 100.0 : v; };
  const double zs = paper_round(p.bed.surface_z_m);
  const double a = 0.5 * g, b = -p.vG.y(), c = zs - p.G.y();
  double t_bed = (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);  // the later (descending) root
  auto pos = [&](double t) { return Eigen::Vector2d(p.G.x() + p.vG.x() * t, p.G.y() + p.vG.y() * t - 0.5 * g * t * t); };
  // If the parabola leaves the circle first, the ball meets the shell: find that time by bisection.
  double t_end = t_bed;
  if (pos(t_bed).norm() > R) {
    double lo = 1e-9, hi = t_bed;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (pos(mid).norm() < R ? lo : hi) = mid;
    }
    t_end = lo;
    p.lands_on_bed = false;
  }
  p.flight_time_s = t_end;
  p.D = pos(t_end);
  p.D = {paper_round(p.D.x()), paper_round(p.D.y())};
  // Eqs. (2)-(7): the shell point nearest to D is its radial projection.
  p.B = R * p.D / p.D.norm();
  p.theta_deg = shell_theta_deg(p.B.x(), p.B.y());
  const Eigen::Vector2d vD(p.vG.x(), p.vG.y() - g * t_end);
  p.impact_speed_m_s = vD.norm();
  const double apex_z = p.G.y() + p.vG.y() * p.vG.y() / (2 * g);
  p.drop_height_m = apex_z - p.D.y();
  return p;
}

const char* const kTheoryCsvHeader =
    "fill_pct,bed_height_m,G_y_m,G_z_m,vG_y_m_s,vG_z_m_s,D_y_m,D_z_m,B_y_m,B_z_m,theta_B_deg,flight_time_s,impact_speed_m_s,cos_alpha,"
    "cos_alpha_rounding";

std::string theory_csv_row(const TheoryPoint& p, CosAlphaRounding r) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%g,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.2f,%.4f,%.4f,%.4f,%s", p.fill_pct, p.bed.height_m, p.G.x(),
                p.G.y(), p.vG.x(), p.vG.y(), p.D.x(), p.D.y(), p.B.x(), p.B.y(), wrap_rounded_deg(p.theta_deg, 2), p.flight_time_s,
                p.impact_speed_m_s, p.cos_alpha, rounding_name(r));
  return buf;
}

}  // namespace millsim
