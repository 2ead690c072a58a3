#include "observe/charge_profile.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/frame_totals.h"
#include "scene/shell_angle.h"
#include "util/output.h"

namespace millsim {

void analyse_profile(ProfileResult& r) {
  const int n = int(r.solid_fraction.size());
  const double bin = 360.0 / n;
  const auto peak = std::max_element(r.solid_fraction.begin(), r.solid_fraction.end());
  r.threshold = 0.5 * (*peak);
  int above = 0;
  for (double f : r.solid_fraction) above += f >= r.threshold;
  r.has_footprint = *peak > 0 && above < n;
  if (!r.has_footprint) return;
  const int k = int(peak - r.solid_fraction.begin());
  // Walk from the peak against the rotation to the toe, and with it to the shoulder.
  int lo = k, hi = k;
  while (r.solid_fraction[(lo - 1 + n) % n] >= r.threshold) lo = (lo - 1 + n) % n;
  while (r.solid_fraction[(hi + 1) % n] >= r.threshold) hi = (hi + 1) % n;
  r.toe_deg = lo * bin;             // the lower edge of the first bin of the footprint
  r.shoulder_deg = (hi + 1) * bin;  // the upper edge of the last bin
  r.toe_deg = std::fmod(r.toe_deg + 360.0, 360.0);
  r.shoulder_deg = std::fmod(r.shoulder_deg + 360.0, 360.0);
}

void ChargeProfile::begin(const RunContext& ctx, const Frame&) {
  scene_ = &ctx.scene;
  dir_ = ctx.out_dir;
  const double R = ctx.scene.mill.radius_m;
  const double h = ctx.scene.mill.liner.lifters > 0 ? ctx.scene.mill.liner.lifter_height_m : 0.0;
  band_ = h + 2 * ctx.scene.balls.largest_diameter_m();
  r_in_ = R - band_;
  cell_volume_ = 0.5 * (2 * std::numbers::pi / kBins) * (R * R - r_in_ * r_in_) * ctx.scene.run.slice_length_m;
  clock_ = SimClock(ctx.scene.run.startup_s, ctx.scene.outputs.timeseries_every_s);
  solid_.assign(kBins, 0.0);
}

void ChargeProfile::observe(const Frame& f) {
  if (!clock_.tick(f.time_s)) return;
  const auto& P = *f.props;
  Eigen::Vector3d mr(0, 0, 0);
  double m = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    const Eigen::Vector3d& x = f.position_m[i];
    mr += P.mass_kg[i] * x;
    m += P.mass_kg[i];
    if (x.y() * x.y() + x.z() * x.z() < r_in_ * r_in_) continue;
    const int b = std::min(kBins - 1, int(shell_theta_deg(x.y(), x.z()) / (360.0 / kBins)));
    solid_[b] += 4.0 / 3.0 * std::numbers::pi * std::pow(P.radius_m[i], 3);
  }
  if (m > 0) com_sum_ += mr / m;
  if (P.balls > 0) {
    cataract_sum_ += double(frame_totals(f, scene_->run.gravity_m_s2).airborne_above_axis) / P.balls;
    // Balls that turn with the drum: velocity within 10 % of omega R of the drum's own motion there.
    const Eigen::Vector3d w(-f.drum_speed_rad_s, 0, 0);
    const double tol = 0.1 * f.drum_speed_rad_s * scene_->mill.radius_m;
    int with_drum = 0;
    for (int i = 0; i < P.balls; ++i) with_drum += (f.velocity_m_s[i] - w.cross(f.position_m[i])).norm() < tol;
    corotate_sum_ += double(with_drum) / P.balls;
  }
  ++samples_;
}

ProfileResult ChargeProfile::result() const {
  ProfileResult r;
  for (int b = 0; b < kBins; ++b) {
    r.theta_deg.push_back((b + 0.5) * 360.0 / kBins);
    r.solid_fraction.push_back(samples_ ? solid_[b] / samples_ / cell_volume_ : 0.0);
  }
  analyse_profile(r);
  if (samples_) {
    const Eigen::Vector3d com = com_sum_ / samples_;
    r.com_angle_deg = shell_theta_deg(com.y(), com.z());
    r.cataracting_fraction = cataract_sum_ / samples_;
    r.corotating_fraction = corotate_sum_ / samples_;
  }
  // Cataracting from 2 % of the balls airborne above the axis: the threshold lies between what the cascading
  // beds (bare shells of the liner study, the 30 %-critical stability case, which the earlier 1 % put either
  // way by the realisation) and the cataracting ones gave (docs/tracker.md).
  r.regime = r.corotating_fraction >= 0.75 ? "centrifuging" : r.cataracting_fraction >= kCataractingFraction ? "cataracting" : "cascading";
  return r;
}

void ChargeProfile::finish(Measurements& j, bool) {
  const ProfileResult r = result();
  j.put_count("profile_samples", samples_);
  j.put_number("shoulder_deg", r.has_footprint ? r.shoulder_deg : NAN, NAN, samples_);
  j.put_number("toe_deg", r.has_footprint ? r.toe_deg : NAN, NAN, samples_);
  j.put_number("com_angle_deg", r.com_angle_deg, NAN, samples_);
  j.put_text("regime", r.regime);
  j.put_number("corotating_ball_fraction", r.corotating_fraction, NAN, samples_);
  j.put_number("profile_band_m", band_);
  j.put_number("profile_threshold", r.threshold);
  if (dir_.empty()) return;
  // The band and the threshold are in summary.json (profile_band_m, profile_threshold); docs/outputs.md.
  AtomicFile csv(join_path(dir_, "profile.csv"));
  csv << "theta_deg,solid_fraction\n";
  for (int b = 0; b < kBins; ++b) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f,%.5f\n", r.theta_deg[b], r.solid_fraction[b]);
    csv << buf;
  }
  csv.commit();
}

void ChargeProfile::save(StateWriter& w) const {
  w.put("profile.clock", clock_);
  w.put("profile.samples", samples_);
  w.put("profile.solid_m3", solid_);
  w.put("profile.com_sum_m", com_sum_);
  w.put("profile.cataract_sum", cataract_sum_);
  w.put("profile.corotate_sum", corotate_sum_);
}

void ChargeProfile::resume(const RunContext& ctx, const Frame& f, StateReader& r) {
  begin(ctx, f);
  r.get("profile.clock", clock_);
  r.get("profile.samples", samples_);
  r.get("profile.solid_m3", solid_, kBins);
  r.get("profile.com_sum_m", com_sum_);
  r.get("profile.cataract_sum", cataract_sum_);
  r.get("profile.corotate_sum", corotate_sum_);
}

}  // namespace millsim
