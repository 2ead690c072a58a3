// Statistics for measurements and reports, in one place: order statistics (quantiles by linear
// interpolation, type 7 of Hyndman & Fan), the standard error of a median from its inter-quartile range,
// the standard error of a mean from block means, and the weighted straight-line fit.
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

/// sqrt(pi / 2) / 1.3490: the standard error of a median of n normal samples is sqrt(pi / 2) sigma / sqrt(n)
/// (1.2533 sigma / sqrt(n)), and the normal's inter-quartile range is 1.3490 sigma.
inline constexpr double kMedianSePerIqr = 1.2533141373155 / 1.3489795003921;

/// Standard error of the median of n samples whose inter-quartile range is `iqr` (normal approximation);
/// NaN when n < 1 or the IQR is not finite. Same unit as the IQR.
inline double median_se(double iqr_value, double n) {
  return n >= 1 && std::isfinite(iqr_value) ? kMedianSePerIqr * iqr_value / std::sqrt(n) : std::nan("");
}

/// Standard error of the mean of `blocks` block means (blocks long enough to be nearly independent):
/// sd / sqrt(n) with the n - 1 sample variance; NaN for fewer than two blocks.
double block_mean_se(const std::vector<double>& blocks);

/// Weighted least-squares line y = a + b x (weights 1 / se^2). When the points scatter more than their
/// standard errors allow (chi^2 / dof > 1), the parameter covariance is scaled up by chi^2 / dof.
struct LinearFit {
  bool ok = false;                          ///< at least two points with finite values and positive standard errors
  int n = 0;                                ///< points used
  double a = 0, b = 0;                      ///< intercept (unit of y) and slope (unit of y per unit of x)
  double var_a = 0, var_b = 0, cov_ab = 0;  ///< covariance of (a, b), scaled as above
  double chi2 = 0;                          ///< chi^2 of the residuals (unscaled)
  double scale = 1;                         ///< max(1, chi^2 / dof) (1 for two points)
  /// Standard error of the slope with lack of fit: scaled by sqrt(chi^2 / dof) when the points scatter more
  /// than their errors allow. A trend is called resolved on this one.
  double slope_se() const { return std::sqrt(var_b); }
  /// Standard error of the slope from the points' own errors alone (before the chi^2 scaling).
  double slope_se_unscaled() const { return std::sqrt(var_b / scale); }
  /// chi^2 / degrees of freedom (NaN for two points: no freedom to judge the fit).
  double chi2_per_dof() const { return n > 2 ? chi2 / (n - 2) : std::nan(""); }
};
/// Points with a non-finite x or y, or a standard error that is not finite and positive, are left out.
LinearFit weighted_line_fit(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& se);

/// Ordinary least-squares slope of y against x (NaN for fewer than two distinct x).
double line_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace millsim
