// ShellImpactMap: where the charge strikes the mill shell, binned by shell angle theta (deg, from the
// bottom point C in the rotation direction, scene.h), over the statistics window.
//
// Two readings side by side:
//  1. Direct: every particle-shell contact (staves and lifters; end walls are left out) in the fixed frame
//     and in the shell's rotating frame (theta_rot = theta - drum angle, so a lifter keeps its angle).
//     Per bin: the normal impulse of all contacts (the load the shell carries, N s), and the impacts — a
//     contact that begins this step (the particle touched no shell the step before) with an approach speed
//     of at least min_approach_m_s — with their impact energy 1/2 m v_n^2, v_n the particle's normal
//     velocity towards the wall relative to the moving shell surface in the step before contact (J).
//  2. The paper's construction: every tracked flight (FlightTracker) that ends on the charge below the
//     axis loads the shell at B, the shell point nearest its collision point D, with its impact energy
//     1/2 m |v_D|^2 (J).
// The angle of maximum vibration is the peak of the impact-energy density smoothed with a circular
// Gaussian (sigma smoothing_sigma_deg), its width the full width at half maximum; its standard error comes
// from the peaks of blocks of block_s each. Writes DIR/shell_impacts.csv and DIR/shell_impacts.png.
#pragma once

#include <memory>
#include <vector>

#include "observe/angular_histogram.h"
#include "observe/blocked_histogram.h"
#include "observe/flight_tracker.h"
#include "observe/observer.h"

namespace millsim {

struct ShellImpactSettings {
  double bin_deg = 1.0;              ///< angular bin. deg
  double smoothing_sigma_deg = 3.0;  ///< Gaussian smoothing of the densities (about two ball diameters at R = 1.75 m). deg
  double min_approach_m_s = 0.05;    ///< slower contact onsets are resting-contact chatter, not impacts. m/s
  double block_s = 0.5;              ///< block length for the standard error of the peak angle. s
};

class ShellImpactMap final : public Observer {
 public:
  explicit ShellImpactMap(ShellImpactSettings s = {}) : s_(s) {}
  void begin(const RunContext& ctx, const Frame& initial) override;
  void observe(const Frame& f) override;
  void finish(Measurements& summary, bool partial) override;
  bool checkpointable() const override { return true; }
  void save(StateWriter& w) const override;
  void resume(const RunContext& ctx, const Frame& f, StateReader& r) override;

  /// Direct impacts, fixed frame: impact energy per bin. J
  const AngularHistogram& impact_energy() const { return energy_.whole; }
  /// Charge impacts attributed to B (the paper's construction): impact energy per bin. J
  const AngularHistogram& charge_energy() const { return charge_energy_.whole; }
  ShellPeak direct_peak() const;
  ShellPeak charge_peak() const;
  long impacts() const { return impacts_; }

 private:
  ShellImpactSettings s_;
  const Scene* scene_ = nullptr;
  std::string dir_;
  const FlightTracker* flights_ = nullptr;  // the run's (RunContext::flights) or own_flights_
  std::unique_ptr<FlightTracker> own_flights_;
  size_t flights_seen_ = 0;
  std::vector<Eigen::Vector3d> prev_v_;   // particle velocities of the previous frame. m/s
  std::vector<char> prev_touch_, touch_;  // particle touched the shell in the previous / this frame
  bool have_prev_ = false;
  // Fixed frame; the impact energy with its time blocks, for the peak's errors.
  AngularHistogram count_{1}, impulse_{1};
  BlockedHistogram energy_{1};
  // Rotating (shell) frame.
  AngularHistogram count_rot_{1}, energy_rot_{1}, impulse_rot_{1};
  // The paper's construction.
  AngularHistogram charge_count_{1};
  BlockedHistogram charge_energy_{1};
  BlockClock clock_;
  double window_s_ = 0;  // statistics window covered. s
  long impacts_ = 0, charge_impacts_ = 0;
  double last_t_ = 0;
};

}  // namespace millsim
