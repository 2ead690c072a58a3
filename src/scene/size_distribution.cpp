#include "scene/size_distribution.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace millsim {

std::vector<SizeClass> size_classes(const SizeTable& t) {
  std::vector<SizeClass> c;
  for (size_t i = 1; i < t.size(); ++i)
    c.push_back(SizeClass{t[i - 1].diameter_m, t[i].diameter_m, t[i].cum_mass_fraction - t[i - 1].cum_mass_fraction});
  return c;
}

SizeTable rosin_rammler_table(double d63_m, double n, double d_min_m, double d_max_m, int classes) {
  const auto F = [&](double d) { return 1 - std::exp(-std::pow(d / d63_m, n)); };
  const double f0 = F(d_min_m), f1 = F(d_max_m);
  SizeTable t;
  for (int i = 0; i <= classes; ++i) {
    // Equal diameter ratios; the ends exactly the bounds.
    const double d = i == 0 ? d_min_m : i == classes ? d_max_m : d_min_m * std::pow(d_max_m / d_min_m, double(i) / classes);
    const double f = i == 0 ? 0.0 : i == classes ? 1.0 : (F(d) - f0) / (f1 - f0);
    t.push_back(SizePoint{d, f});
  }
  return t;
}

double class_diameter_m(const SizeClass& c, double u) {
  const double lo = c.diameter_lo_m, hi = c.diameter_hi_m;
  if (!(hi > lo)) return lo;
  // Count density ~ d^-3 on [lo, hi]: cumulative count ~ lo^-2 - d^-2.
  const double a = 1 / (lo * lo), b = 1 / (hi * hi);
  return std::min(hi, 1 / std::sqrt(a - u * (a - b)));
}

double class_particles_per_kg(const SizeClass& c, double density_kg_m3) {
  const double lo = c.diameter_lo_m, hi = c.diameter_hi_m;
  const double k = 6 / (std::numbers::pi * density_kg_m3);  // 1 / m(d) = k / d^3
  if (!(hi > lo)) return k / (lo * lo * lo);
  // The mean of k / d^3 over d evenly in [lo, hi].
  return k * 0.5 * (1 / (lo * lo) - 1 / (hi * hi)) / (hi - lo);
}

double table_particles_per_kg(const SizeTable& t, double density_kg_m3) {
  double per_kg = 0;
  for (const SizeClass& c : size_classes(t)) per_kg += c.mass_fraction * class_particles_per_kg(c, density_kg_m3);
  return per_kg;
}

double table_diameter_at_m(const SizeTable& t, double f) {
  for (size_t i = 1; i < t.size(); ++i)
    if (t[i].cum_mass_fraction >= f) {
      const double f0 = t[i - 1].cum_mass_fraction, f1 = t[i].cum_mass_fraction;
      const double s = f1 > f0 ? (f - f0) / (f1 - f0) : 0.0;
      return t[i - 1].diameter_m + s * (t[i].diameter_m - t[i - 1].diameter_m);
    }
  return t.empty() ? 0.0 : t.back().diameter_m;
}

}  // namespace millsim
