// A progress line on stderr (simulated time, rate, ETA), shown only when stderr is a terminal.
#pragma once

#include <chrono>
#include <string>

namespace millsim {

class ProgressBar {
 public:
  ProgressBar(double t_begin_s, double t_end_s, bool enabled);
  /// Redraws at most ~5 times a second.
  void update(double t_s);
  /// Clears the line.
  void done();
  static bool stderr_is_terminal();

 private:
  double t0_, t1_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace millsim
