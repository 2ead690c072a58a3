#include "util/progress.h"

#include <unistd.h>
#include <cstdio>

namespace millsim {

ProgressBar::ProgressBar(double t0, double t1, bool enabled)
    : t0_(t0), t1_(t1), enabled_(enabled), start_(std::chrono::steady_clock::now()), last_(start_) {}

bool ProgressBar::stderr_is_terminal() { return ::isatty(2) == 1; }

void ProgressBar::update(double t) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  const double wall = std::chrono::duration<double>(now - start_).count();
  const double frac = (t - t0_) / (t1_ - t0_);
  const double rate = wall > 0 ? (t - t0_) / wall : 0;  // simulated s per wall s
  const double eta = rate > 0 ? (t1_ - t) / rate : 0;
  const int width = 30, filled = static_cast<int>(frac * width + 0.5);
  std::fprintf(stderr, "\r[%.*s%*s] t = %7.3f / %.3f s  %6.3f sim-s/s  ETA %4.0f s ", filled, "##############################", width - filled, "", t,
               t1_, rate, eta);
  std::fflush(stderr);
}

void ProgressBar::done() {
  if (!enabled_) return;
  std::fprintf(stderr, "\r%100s\r", "");
  std::fflush(stderr);
}

}  // namespace millsim
