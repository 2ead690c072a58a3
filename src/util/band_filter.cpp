#include "util/band_filter.h"

#include <cmath>
#include <numbers>

namespace millsim {

double BandFilter::Biquad::operator()(double x) {
  const double y = b0 * x + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
  x2 = x1, x1 = x, y2 = y1, y1 = y;
  return y;
}

BandFilter::BandFilter(double low_hz, double high_hz, double rate_hz) {
  const double q = 1 / std::numbers::sqrt2;
  const auto design = [&](double f, bool high) {
    const double w = 2 * std::numbers::pi * f / rate_hz;
    const double alpha = std::sin(w) / (2 * q), c = std::cos(w), a0 = 1 + alpha;
    Biquad b;
    b.b0 = (high ? (1 + c) : (1 - c)) / 2 / a0;
    b.b1 = (high ? -(1 + c) : (1 - c)) / a0;
    b.b2 = b.b0;
    b.a1 = -2 * c / a0;
    b.a2 = (1 - alpha) / a0;
    return b;
  };
  hp_ = design(low_hz, true);
  lp_ = design(high_hz, false);
}

double BandFilter::operator()(double x) { return lp_(hp_(x)); }

std::array<double, 8> BandFilter::state() const { return {hp_.x1, hp_.x2, hp_.y1, hp_.y2, lp_.x1, lp_.x2, lp_.y1, lp_.y2}; }

void BandFilter::set_state(const std::array<double, 8>& s) {
  hp_.x1 = s[0], hp_.x2 = s[1], hp_.y1 = s[2], hp_.y2 = s[3];
  lp_.x1 = s[4], lp_.x2 = s[5], lp_.y1 = s[6], lp_.y2 = s[7];
}

}  // namespace millsim
