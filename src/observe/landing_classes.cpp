#include "observe/landing_classes.h"

#include <algorithm>
#include <cmath>

#include "scene/shell_angle.h"
#include "util/stats.h"

namespace millsim {

LandingClass landing_class(double t) { return t < 360.0 ? LandingClass::Toe : t < 390.0 ? LandingClass::PastC : LandingClass::Rising; }

const char* landing_class_name(LandingClass c) {
  switch (c) {
    case LandingClass::Toe:
      return "toe";
    case LandingClass::PastC:
      return "past_c";
    case LandingClass::Rising:
      return "rising";
  }
  return "?";
}

double angle_mode_deg(const std::vector<double>& a, double h) {
  if (a.empty()) return std::nan("");
  // The angles in 0.1 deg bins, then the kernel over the bins (+-6 bandwidths): the density's peak to 0.1 deg.
  const double step = 0.1;
  const auto [lo_it, hi_it] = std::minmax_element(a.begin(), a.end());
  const double lo = *lo_it;
  const int n = int((*hi_it - lo) / step) + 1;
  std::vector<int> hist(size_t(n), 0);
  for (double v : a) ++hist[size_t(std::min(n - 1, int((v - lo) / step)))];
  const int reach = int(std::ceil(6 * h / step));
  std::vector<double> kernel(size_t(2 * reach + 1));
  for (int k = -reach; k <= reach; ++k) kernel[size_t(k + reach)] = std::exp(-0.5 * (k * step / h) * (k * step / h));
  double best = -1;
  int at = 0;
  for (int b = 0; b < n; ++b) {
    double d = 0;
    for (int k = std::max(0, b - reach); k <= std::min(n - 1, b + reach); ++k)
      if (hist[size_t(k)]) d += hist[size_t(k)] * kernel[size_t(k - b + reach)];
    if (d > best) {
      best = d;
      at = b;
    }
  }
  return lo + (at + 0.5) * step;
}

LandingSplit split_landings(const std::vector<Flight>& flights) {
  LandingSplit s;
  std::array<std::vector<double>, kLandingClasses> by_class;
  std::vector<double> detach;
  for (const auto& fl : flights) {
    ++s.flights;
    const double d = fl.detach_theta_deg;
    detach.push_back(d >= 270.0 ? d - 360.0 : d);  // [-90, 270): the lifting side and over the top
    if (!fl.lands_below_axis) continue;
    ++s.landings;
    const double t = shell_theta_unwrapped_deg(fl.theta_B_deg);
    by_class[size_t(landing_class(t))].push_back(t);
  }
  for (int k = 0; k < kLandingClasses; ++k) {
    const auto& v = by_class[size_t(k)];
    LandingClassStats& c = s.classes[size_t(k)];
    c.count = int(v.size());
    const double n = s.landings;
    c.fraction = n > 0 ? c.count / n : std::nan("");
    c.fraction_se = n > 0 ? std::sqrt(c.fraction * (1 - c.fraction) / n) : std::nan("");
    c.median_deg = median(v);
    c.median_se_deg = median_se(iqr(v), double(v.size()));
    c.mode_deg = angle_mode_deg(v, kLandingModeBandwidthDeg);
  }
  s.detach_median_deg = median(detach);
  s.detach_q1_deg = quantile(detach, 0.25);
  s.detach_q3_deg = quantile(detach, 0.75);
  return s;
}

void put_landing_split(Measurements& j, const LandingSplit& s) {
  const auto wrap = shell_theta_wrapped_deg;
  for (int k = 0; k < kLandingClasses; ++k) {
    const LandingClassStats& c = s.classes[size_t(k)];
    const std::string name = std::string("theta_B_") + landing_class_name(LandingClass(k));
    j.put_number(name + "_fraction", c.fraction, c.fraction_se, s.landings);
    j.put_number(name + "_median_deg", wrap(c.median_deg), c.median_se_deg, c.count);
    j.put_number(name + "_mode_deg", wrap(c.mode_deg), NAN, c.count);
  }
  j.put_number("detach_theta_q1_deg", wrap(s.detach_q1_deg), NAN, s.flights);
  j.put_number("detach_theta_q3_deg", wrap(s.detach_q3_deg), NAN, s.flights);
}

}  // namespace millsim
