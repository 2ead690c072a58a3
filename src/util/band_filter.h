// BandFilter: a band-pass of a sampled signal, as an accelerometer's conditioning (Part II's processing of the
// paper: band-pass, then the RMS per segment of a revolution). A second-order Butterworth high-pass at the
// lower corner in series with a second-order Butterworth low-pass at the upper one, each a biquad from the
// bilinear transform with the corner pre-warped (Bristow-Johnson's cookbook, Q = 1/sqrt(2)): -3 dB at each
// corner, 40 dB per decade outside the band.
#pragma once

#include <array>

namespace millsim {

class BandFilter {
 public:
  /// Corners in Hz at the sample rate `rate_hz`; 0 < low < high < rate / 2 (not checked here: the scene does).
  BandFilter(double low_hz, double high_hz, double rate_hz);
  /// The next output for input x.
  double operator()(double x);
  /// The filter's state (4 per biquad) for a checkpoint, and back.
  std::array<double, 8> state() const;
  void set_state(const std::array<double, 8>& s);

 private:
  struct Biquad {
    double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;  // normalised by a0
    double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
    double operator()(double x);
  };
  Biquad hp_, lp_;
};

}  // namespace millsim
