// WelchPsd: the power spectral density of a sampled signal by Welch's method, fed sample by sample: segments of
// 2^k samples overlapping by half, each Hann-windowed, its periodogram averaged; one-sided, in (unit)^2 / Hz,
// normalised so that the PSD's integral over frequency is the signal's mean square (Parseval, within the
// window's leakage).
#pragma once

#include <complex>
#include <vector>

namespace millsim {

class WelchPsd {
 public:
  /// Segments of `segment` samples (a power of two >= 16) at `rate_hz`.
  WelchPsd(int segment, double rate_hz);
  void add(double x);
  int segments() const { return segments_; }
  /// Frequency of bin k (0 .. segment / 2). Hz
  double frequency_hz(int k) const { return k * rate_ / n_; }
  /// The averaged one-sided PSD, bins 0 .. segment / 2 (empty before the first full segment). unit^2 / Hz
  std::vector<double> psd() const;
  /// State for a checkpoint (the partial buffer, the sum, the count), and back.
  std::vector<double> state() const;
  void set_state(const std::vector<double>& s);

 private:
  void flush();
  int n_;
  double rate_;
  std::vector<double> window_, buffer_, sum_;
  int segments_ = 0;
};

/// In-place radix-2 FFT (forward, no scaling) of a power-of-two length.
void fft_radix2(std::vector<std::complex<double>>& a);

}  // namespace millsim
