#include "observe/angular_histogram.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace millsim {

double wrap_deg(double t) {
  t = std::fmod(t, 360.0);
  if (t < 0) t += 360.0;
  if (t >= 360.0) t -= 360.0;
  return t;
}

AngularHistogram::AngularHistogram(double bin_deg) : bin_deg_(bin_deg) {
  const double n = 360.0 / bin_deg;
  if (!(bin_deg > 0) || std::abs(n - std::round(n)) > 1e-9) throw std::invalid_argument("AngularHistogram: bin_deg must divide 360");
  sum_.assign(size_t(std::lround(n)), 0.0);
}

void AngularHistogram::add(double theta_deg, double w) {
  if (!std::isfinite(theta_deg) || !std::isfinite(w)) return;
  int i = int(wrap_deg(theta_deg) / bin_deg_);
  if (i >= bins()) i = bins() - 1;
  sum_[size_t(i)] += w;
}

void AngularHistogram::add(const AngularHistogram& o) {
  if (o.bins() != bins()) throw std::invalid_argument("AngularHistogram: adding histograms of different binning");
  for (size_t i = 0; i < sum_.size(); ++i) sum_[i] += o.sum_[i];
}

void AngularHistogram::clear() { std::fill(sum_.begin(), sum_.end(), 0.0); }

double AngularHistogram::total() const {
  double s = 0;
  for (double v : sum_) s += v;
  return s;
}

std::vector<double> AngularHistogram::smoothed_density(double sigma_deg) const {
  const int n = bins();
  std::vector<double> out(size_t(n), 0.0);
  if (!(sigma_deg > 0)) {
    for (int i = 0; i < n; ++i) out[size_t(i)] = sum_[size_t(i)] / bin_deg_;
    return out;
  }
  // Circular convolution with a normalised Gaussian sampled at the bin spacing (out to 4 sigma).
  const int reach = std::min(n / 2, int(std::ceil(4 * sigma_deg / bin_deg_)));
  std::vector<double> k(size_t(2 * reach + 1));
  double ks = 0;
  for (int d = -reach; d <= reach; ++d) ks += k[size_t(d + reach)] = std::exp(-0.5 * std::pow(d * bin_deg_ / sigma_deg, 2));
  for (double& v : k) v /= ks;
  for (int i = 0; i < n; ++i) {
    const double s = sum_[size_t(i)];
    if (s == 0) continue;
    for (int d = -reach; d <= reach; ++d) out[size_t(((i + d) % n + n) % n)] += s * k[size_t(d + reach)] / bin_deg_;
  }
  return out;
}

AngularPeak find_angular_peak(const std::vector<double>& y, double bin_deg) {
  AngularPeak p;
  const int n = int(y.size());
  if (n < 3) return p;
  const int i = int(std::max_element(y.begin(), y.end()) - y.begin());
  const double top = y[size_t(i)];
  if (!(top > 0)) return p;
  auto at = [&](int k) { return y[size_t(((k % n) + n) % n)]; };
  // Parabola through the largest bin and its neighbours: offset of the vertex in bins, within [-0.5, 0.5].
  const double ym = at(i - 1), yp = at(i + 1), den = ym - 2 * top + yp;
  const double off = den < 0 ? std::clamp(0.5 * (ym - yp) / den, -0.5, 0.5) : 0.0;
  p.theta_deg = wrap_deg((i + 0.5 + off) * bin_deg);
  p.height = top - 0.25 * (ym - yp) * off;
  // Half-maximum crossings on either side, linear between bins.
  const double half = 0.5 * top;
  double left = NAN, right = NAN;
  for (int d = 1; d < n; ++d)
    if (at(i - d) < half) {
      left = d - (half - at(i - d)) / (at(i - d + 1) - at(i - d));
      break;
    }
  for (int d = 1; d < n; ++d)
    if (at(i + d) < half) {
      right = d - (half - at(i + d)) / (at(i + d - 1) - at(i + d));
      break;
    }
  if (!std::isfinite(left) || !std::isfinite(right)) return p;
  p.width_deg = (left + right) * bin_deg;
  p.found = p.width_deg < 360.0;
  return p;
}

void AngularHistogram::save(StateWriter& w) const {
  w.put("histogram.bin_deg", bin_deg_);
  w.put("histogram.sums", sum_);
}

void AngularHistogram::restore(StateReader& r) {
  r.get("histogram.bin_deg", bin_deg_);
  r.get("histogram.sums", sum_);
  if (!(bin_deg_ > 0) || std::abs(double(sum_.size()) * bin_deg_ - 360.0) > 1e-6) r.fail("histogram.sums", "bins do not cover 360 degrees");
}

void save_histograms(StateWriter& w, const char* key, const std::vector<AngularHistogram>& hs) {
  w.put(key, std::uint64_t(hs.size()));
  for (const AngularHistogram& h : hs) h.save(w);
}

void restore_histograms(StateReader& r, const char* key, double bin_deg, std::vector<AngularHistogram>& hs) {
  const auto n = r.value<std::uint64_t>(key);
  if (n > 1000000) r.fail(key, "implausible block count");
  hs.assign(size_t(n), AngularHistogram(bin_deg));
  for (AngularHistogram& h : hs) h.restore(r);
}

}  // namespace millsim
