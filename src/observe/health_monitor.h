// HealthMonitor: checks every frame for numerical trouble. With run.on_health = "stop" (default) the
// first failure throws RunError naming the step, time, particle and check; with "warn" it counts and
// the run goes on. Nothing is ever deleted from the simulation.
#pragma once

#include <array>
#include <set>
#include <string>

#include "observe/observer.h"

namespace millsim {

class HealthMonitor final : public Observer {
 public:
  /// The checks, in the order of the summary's `health` object.
  enum Check { NonFinite = 0, Escaped, Overlap, Speed, Energy, kChecks };
  static const char* check_name(int c);

  void begin(const RunContext& ctx, const Frame& initial) override;
  void observe(const Frame& f) override;
  /// The frame's totals answer every check while all is well; the particles are read (to find the culprit,
  /// to name it) only when a check fails.
  FrameParts reads(const Frame& f) const override;
  void finish(Measurements& summary, bool partial) override;
  bool checkpointable() const override { return true; }
  void save(StateWriter& w) const override;
  void resume(const RunContext& ctx, const Frame& f, StateReader& r) override;

  /// Steps on which each check failed.
  const std::array<long, kChecks>& counts() const { return counts_; }
  /// Distinct particles found outside the drum.
  std::size_t escaped() const { return escaped_.size(); }
  /// The first failure's message ("" if none).
  const std::string& first_failure() const { return first_; }
  /// Largest overlap / radius seen.
  double max_overlap_rel() const { return max_overlap_rel_; }

 private:
  void fail(int check, const Frame& f, int particle, const std::string& what);
  // The checks' rules, for observe() and reads() alike.
  bool inside(const FrameTotals& t) const { return t.finite && t.max_radial2 <= shell_r_ * shell_r_ && t.max_abs_x <= half_x_; }
  bool too_fast(double speed_m_s) const { return speed_m_s > speed_limit_; }
  bool too_fast_light(double speed_m_s) const { return speed_m_s > light_speed_limit_; }
  bool too_energetic(double kinetic_J) const { return kinetic_J > energy_limit_; }
  bool too_deep(const Frame& f) const { return f.max_overlap_rel > scene_->run.max_overlap_rel; }

  const Scene* scene_ = nullptr;
  double shell_r_ = 0, half_x_ = 0;
  double speed_factor_ = 1.5, speed_limit_ = 0, energy_limit_ = 0;  // speed limit: factor x the physical bound (1), m/s; J
  double light_speed_limit_ = 0;  // speed limit of the particles that are not balls (coal): see begin(). m/s
  std::array<long, kChecks> counts_{};
  std::set<int> escaped_;
  std::string first_;
  double max_overlap_rel_ = 0;
};

}  // namespace millsim
