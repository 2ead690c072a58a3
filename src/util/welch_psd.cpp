#include "util/welch_psd.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace millsim {

void fft_radix2(std::vector<std::complex<double>>& a) {
  const size_t n = a.size();
  for (size_t i = 1, j = 0; i < n; ++i) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    const double ang = -2 * std::numbers::pi / double(len);
    const std::complex<double> wl(std::cos(ang), std::sin(ang));
    for (size_t i = 0; i < n; i += len) {
      std::complex<double> w(1, 0);
      for (size_t k = 0; k < len / 2; ++k, w *= wl) {
        const auto u = a[i + k], v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
      }
    }
  }
}

WelchPsd::WelchPsd(int segment, double rate_hz) : n_(segment), rate_(rate_hz) {
  if (segment < 16 || (segment & (segment - 1))) throw std::invalid_argument("WelchPsd: segment must be a power of two >= 16");
  window_.resize(n_);
  for (int i = 0; i < n_; ++i) window_[i] = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * i / n_);  // periodic Hann
  sum_.assign(n_ / 2 + 1, 0.0);
}

void WelchPsd::add(double x) {
  buffer_.push_back(x);
  if (static_cast<int>(buffer_.size()) == n_) flush();
}

void WelchPsd::flush() {
  std::vector<std::complex<double>> a(n_);
  double w2 = 0;
  for (int i = 0; i < n_; ++i) a[i] = buffer_[i] * window_[i], w2 += window_[i] * window_[i];
  fft_radix2(a);
  const double scale = 1 / (rate_ * w2);
  for (int k = 0; k <= n_ / 2; ++k) sum_[k] += std::norm(a[k]) * scale * (k == 0 || k == n_ / 2 ? 1 : 2);
  ++segments_;
  buffer_.erase(buffer_.begin(), buffer_.begin() + n_ / 2);  // half overlap
}

std::vector<double> WelchPsd::psd() const {
  if (segments_ == 0) return {};
  std::vector<double> p(sum_);
  for (double& v : p) v /= segments_;
  return p;
}

std::vector<double> WelchPsd::state() const {
  std::vector<double> s{double(segments_), double(buffer_.size())};
  s.insert(s.end(), buffer_.begin(), buffer_.end());
  s.insert(s.end(), sum_.begin(), sum_.end());
  return s;
}

void WelchPsd::set_state(const std::vector<double>& s) {
  if (s.size() < 2) throw std::invalid_argument("WelchPsd state: too short");
  const size_t nb = static_cast<size_t>(s[1]);
  if (s.size() != 2 + nb + sum_.size() || nb >= static_cast<size_t>(n_)) throw std::invalid_argument("WelchPsd state: wrong size");
  segments_ = static_cast<int>(s[0]);
  buffer_.assign(s.begin() + 2, s.begin() + 2 + nb);
  sum_.assign(s.begin() + 2 + nb, s.end());
}

}  // namespace millsim
