// Small order statistics for reports: quantiles by linear interpolation (type 7 of Hyndman & Fan).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace millsim {

/// The q-quantile (0 <= q <= 1) of the values; NaN for an empty list.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double h = (v.size() - 1) * q;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - lo) * (v[hi] - v[lo]);
}
inline double median(const std::vector<double>& v) { return quantile(v, 0.5); }
/// Inter-quartile range, q75 - q25.
inline double iqr(const std::vector<double>& v) { return quantile(v, 0.75) - quantile(v, 0.25); }

}  // namespace millsim
