#include "observe/blocked_histogram.h"

#include "util/stats.h"

namespace millsim {
namespace {

/// Signed difference a - b wrapped into [-180, 180). deg
double angle_diff(double a, double b) { return wrap_deg(a - b + 180.0) - 180.0; }

/// Jackknife standard error of the FWHM of the blocks' summed map: sqrt((n-1)/n sum_k (w_k - mean w)^2), w_k the
/// width with block k left out. NaN for fewer than 3 blocks or when a leave-one-out map has no peak.
double jackknife_width_se(const std::vector<AngularHistogram>& blocks, double sigma) {
  const size_t n = blocks.size();
  if (n < 3) return NAN;
  std::vector<double> w;
  w.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    AngularHistogram rest(blocks[k].bin_deg());
    for (size_t j = 0; j < n; ++j)
      if (j != k) rest.add(blocks[j]);
    const AngularPeak p = find_angular_peak(rest.smoothed_density(sigma), rest.bin_deg());
    if (!p.found) return NAN;
    w.push_back(p.width_deg);
  }
  double mean = 0;
  for (double x : w) mean += x;
  mean /= double(n);
  double ss = 0;
  for (double x : w) ss += (x - mean) * (x - mean);
  return std::sqrt(double(n - 1) / double(n) * ss);
}

}  // namespace

ShellPeak shell_peak(const AngularHistogram& whole, const std::vector<AngularHistogram>& blocks, double sigma) {
  ShellPeak r;
  r.peak = find_angular_peak(whole.smoothed_density(sigma), whole.bin_deg());
  if (!r.peak.found) return r;
  // The blocks' peaks as offsets from the whole window's (wrapped, so a peak near C is not torn apart);
  // their mean's standard error is the peak's.
  std::vector<double> offsets;
  for (const auto& b : blocks) {
    const AngularPeak p = find_angular_peak(b.smoothed_density(sigma), b.bin_deg());
    if (p.found) offsets.push_back(angle_diff(p.theta_deg, r.peak.theta_deg));
  }
  r.blocks = int(offsets.size());
  if (r.blocks >= 3) r.se_deg = block_mean_se(offsets);
  r.width_se_deg = jackknife_width_se(blocks, sigma);
  return r;
}

void BlockedHistogram::save(StateWriter& w, const char* closed_key) const {
  whole.save(w);
  current.save(w);
  save_histograms(w, closed_key, closed);
}

void BlockedHistogram::restore(StateReader& r, const char* closed_key) {
  whole.restore(r);
  current.restore(r);
  restore_histograms(r, closed_key, whole.bin_deg(), closed);
}

}  // namespace millsim
