// SimClock: the one simulated-time clock of every periodic observer (time series, charge profile, frame
// writer, snapshotter). It ticks when simulated time reaches its next tick (within 1e-12 s) and then
// moves the next tick past that time by whole intervals, so an output falls on the first frame at or
// after each tick and never twice for one tick.
#pragma once

#include <cmath>

namespace millsim {

class SimClock {
 public:
  SimClock() = default;
  /// Ticks at first_s, first_s + every_s, ... (every_s > 0). s
  SimClock(double first_s, double every_s) : next_s_(first_s), every_s_(every_s) {}
  /// Ticks at the multiples of every_s from the first one at or after t0_s. s
  static SimClock multiples(double t0_s, double every_s) { return SimClock(std::ceil(t0_s / every_s - 1e-9) * every_s, every_s); }

  /// True when t_s has reached the next tick (within 1e-12 s), without moving it.
  bool due(double t_s) const { return t_s >= next_s_ - 1e-12; }
  /// True when t_s has reached the next tick; the next tick then moves past t_s.
  bool tick(double t_s) {
    if (!due(t_s)) return false;
    while (next_s_ <= t_s + 1e-12) next_s_ += every_s_;
    return true;
  }
  double next_s() const { return next_s_; }    ///< s
  double every_s() const { return every_s_; }  ///< s

 private:
  double next_s_ = 0, every_s_ = 1;  // s
};

}  // namespace millsim
