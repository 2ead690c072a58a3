#include "util/stats.h"

namespace millsim {

double block_mean_se(const std::vector<double>& blocks) {
  const size_t nb = blocks.size();
  if (nb < 2) return std::nan("");
  double mean = 0, var = 0;
  for (double b : blocks) mean += b / double(nb);
  for (double b : blocks) var += (b - mean) * (b - mean);
  return std::sqrt(var / double(nb - 1) / double(nb));
}

LinearFit weighted_line_fit(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& se) {
  LinearFit f;
  const auto usable = [&](size_t i) { return std::isfinite(x[i]) && std::isfinite(y[i]) && se[i] > 0 && std::isfinite(se[i]); };
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    if (!usable(i)) continue;
    const double w = 1 / (se[i] * se[i]);
    sw += w, sx += w * x[i], sy += w * y[i], sxx += w * x[i] * x[i], sxy += w * x[i] * y[i], ++f.n;
  }
  const double d = sw * sxx - sx * sx;
  if (f.n < 2 || !(d > 0)) return f;
  f.ok = true;
  f.b = (sw * sxy - sx * sy) / d;
  f.a = (sy - f.b * sx) / sw;
  f.var_a = sxx / d, f.var_b = sw / d, f.cov_ab = -sx / d;
  for (size_t i = 0; i < x.size(); ++i) {
    if (!usable(i)) continue;
    const double r = (y[i] - f.a - f.b * x[i]) / se[i];
    f.chi2 += r * r;
  }
  if (f.n > 2) f.scale = std::max(1.0, f.chi2 / (f.n - 2));
  f.var_a *= f.scale, f.var_b *= f.scale, f.cov_ab *= f.scale;
  return f;
}

double line_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < x.size(); ++i) sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  const double d = n * sxx - sx * sx;
  return n >= 2 && d > 0 ? (n * sxy - sx * sy) / d : std::nan("");
}

}  // namespace millsim
