// ChargeProfile: where the charge lies against the shell, time-averaged over the statistics window.
//
// Method: every outputs interval (0.01 s of simulated time) the solid volume of the particles whose
// centres lie in the band within `band` of the shell (lifter height + two largest ball diameters) is
// binned by shell angle in the fixed frame (2 deg bins) and divided by the band's volume. The charge's
// footprint is the contiguous arc round the bin of largest solid fraction where the fraction is at least
// half that largest value: it starts at the toe (falling side) and ends at the shoulder (lifting side).
// The angle of the charge's centre of mass from the bottom (the dynamic angle of repose) comes from the
// time-averaged centre of mass. Regime: centrifuging when on average at least 75 % of the balls turn with
// the drum (their velocity within 10 % of omega R of the drum's motion at their place), cataracting when
// on average at least 2 % of the balls fly above the mill axis, cascading otherwise.
#pragma once

#include <vector>

#include "observe/observer.h"
#include "observe/sim_clock.h"

namespace millsim {

struct ProfileResult {
  std::vector<double> theta_deg;         ///< bin centres. deg
  std::vector<double> solid_fraction;    ///< time-averaged solid fraction of the near-shell band per bin. 1
  double threshold = 0;                  ///< the footprint threshold (half the largest fraction). 1
  bool has_footprint = false;            ///< false: no charge, or it covers the whole shell
  double toe_deg = 0, shoulder_deg = 0;  ///< ends of the footprint. deg
  double com_angle_deg = 0;              ///< shell angle of the time-averaged centre of mass. deg
  double cataracting_fraction = 0;       ///< mean fraction of balls airborne above the axis. 1
  double corotating_fraction = 0;        ///< mean fraction of balls moving with the drum. 1
  std::string regime;                    ///< "cascading", "cataracting" or "centrifuging"
};

/// Time-averaged fraction of the balls airborne above the axis from which the regime is "cataracting". 1
inline constexpr double kCataractingFraction = 0.02;

/// Shoulder, toe and regime from a binned profile (exposed for tests).
void analyse_profile(ProfileResult& r);

class ChargeProfile final : public Observer {
 public:
  static constexpr int kBins = 180;
  void begin(const RunContext& ctx, const Frame& initial) override;
  void observe(const Frame& f) override;
  /// The particles (and the totals) at its clock's ticks only.
  FrameParts reads(const Frame& f) const override { return clock_.due(f.time_s) ? FrameParts::all : FrameParts::totals; }
  void finish(Measurements& summary, bool partial) override;
  bool checkpointable() const override { return true; }
  void save(StateWriter& w) const override;
  void resume(const RunContext& ctx, const Frame& f, StateReader& r) override;
  ProfileResult result() const;

 private:
  const Scene* scene_ = nullptr;
  std::string dir_;
  double band_ = 0, r_in_ = 0, cell_volume_ = 0;
  SimClock clock_;  // from run.startup_s every outputs.timeseries_every_s
  long samples_ = 0;
  std::vector<double> solid_;  // summed solid volume per bin
  Eigen::Vector3d com_sum_{0, 0, 0};
  double cataract_sum_ = 0, corotate_sum_ = 0;
};

}  // namespace millsim
