#include "observe/shell_sensor.h"

#include <cmath>
#include <cstdio>

#include "scene/shell_angle.h"
#include "util/error.h"
#include "util/format.h"

namespace millsim {

void ShellSensor::check_step(const ShellSensorSettings& s, double dt) {
  if (!(0.5 / dt > s.highpass_hz))
    throw InputError("outputs.shell_sensor: the engine's time step " + std::to_string(dt) + " s samples up to " + std::to_string(0.5 / dt) +
                     " Hz, not above the sensor's " + std::to_string(s.highpass_hz) + " Hz high-pass; allowed: engine.dt_s < " +
                     std::to_string(0.5 / s.highpass_hz) + " s with the sensor on");
}

void ShellSensor::begin(const RunContext& ctx, const Frame&) {
  check_step(s_, ctx.engine.dt_s);
  scene_ = &ctx.scene;
  dir_ = ctx.out_dir;
  energy_ = BlockedHistogram(s_.bin_deg);
  clock_ = BlockClock{s_.block_s};
  force_.assign(size_t(s_.sensors), 0.0);
  prev_force_ = y_ = force_;
  if (!dir_.empty()) {
    // Sensor 0: theta_sensor_deg its fixed-frame shell angle from C in the rotation direction (0-360);
    // force_N the normal contact force within its reach; vibration_N the force after the first-order
    // high-pass. The sensor count, reach and corner are in summary.json (shell_sensors, shell_sensor_reach_m,
    // shell_sensor_highpass_hz); docs/outputs.md.
    csv_ = std::make_unique<AtomicFile>(join_path(dir_, "shell_sensor.csv"));
    *csv_ << "t_s,theta_sensor_deg,force_N,vibration_N\n";
  }
}

void ShellSensor::observe(const Frame& f) {
  const int n = s_.sensors;
  const double R = scene_->mill.radius_m, drum_deg = f.drum_angle_rad * 180.0 / M_PI, spacing = 360.0 / n;
  const double reach_deg = 4 * s_.reach_m / R * 180.0 / M_PI;  // contacts farther than 4 sigma are left out. deg
  std::fill(force_.begin(), force_.end(), 0.0);
  for (const auto& c : f.wall_contacts) {
    if (c.wall != WallKind::Shell || !(c.normal_impulse_Ns > 0)) continue;
    // The contact's angle in the shell frame; the sensors near it.
    const double th_rot = wrap_deg(shell_theta_deg(c.point_m.y(), c.point_m.z()) - drum_deg);
    const int k0 = int(std::floor((th_rot - reach_deg) / spacing)), k1 = int(std::ceil((th_rot + reach_deg) / spacing));
    for (int k = k0; k <= k1; ++k) {
      const double d = wrap_deg(th_rot - k * spacing + 180.0) - 180.0;  // deg
      if (std::abs(d) > reach_deg) continue;
      const double s = d * M_PI / 180.0 * R;  // arc length. m
      force_[size_t(((k % n) + n) % n)] += std::exp(-0.5 * s * s / (s_.reach_m * s_.reach_m)) * c.normal_impulse_Ns / f.dt_s;
    }
  }
  // First-order high-pass: y[n] = a (y[n-1] + x[n] - x[n-1]), a = RC / (RC + dt).
  const double rc = 1.0 / (2 * M_PI * s_.highpass_hz), a = rc / (rc + f.dt_s);
  for (int k = 0; k < n; ++k) {
    const size_t q = size_t(k);
    y_[q] = started_ ? a * (y_[q] + force_[q] - prev_force_[q]) : 0.0;
    prev_force_[q] = force_[q];
  }
  started_ = true;
  if (csv_) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.6f,%.3f,%.6g,%.6g\n", f.time_s, wrap_rounded_deg(drum_deg, 3), force_[0], y_[0]);
    *csv_ << buf;
  }
  if (!in_statistics_window(*scene_, f.time_s)) return;
  if (clock_.step(f.time_s, f.dt_s)) energy_.close_block();
  window_s_ += f.dt_s;
  for (int k = 0; k < n; ++k) {
    const double th = wrap_deg(k * spacing + drum_deg), e = y_[size_t(k)] * y_[size_t(k)] * f.dt_s;
    energy_.add(th, e);
  }
}

ShellPeak ShellSensor::peak() const { return energy_.peak(s_.smoothing_sigma_deg); }

void ShellSensor::finish(Measurements& j, bool) {
  const ShellPeak p = peak();
  j.put_count("shell_sensors", s_.sensors);
  j.put_number("shell_sensor_reach_m", s_.reach_m);
  j.put_number("shell_sensor_highpass_hz", s_.highpass_hz);
  j.put_number("shell_sensor_smoothing_sigma_deg", s_.smoothing_sigma_deg);
  j.put_number("theta_peak_sensor_deg", p.peak.found ? p.peak.theta_deg : NAN, p.se_deg, p.blocks);
  j.put_number("theta_peak_sensor_width_deg", p.peak.found ? p.peak.width_deg : NAN, p.width_se_deg);
  j.put_number("theta_peak_sensor_width_se_deg", p.peak.found ? p.width_se_deg : NAN);
  j.put_number("theta_peak_sensor_se_deg", p.se_deg);
  if (dir_.empty()) return;
  csv_->commit();
  // Mean-square vibration per sensor pass: the sensors spend n dt / 360 * bin of every step in a bin.
  const double sg = s_.smoothing_sigma_deg, per_bin_time = window_s_ * s_.sensors * s_.bin_deg / 360.0;
  const auto sm = energy_.whole.smoothed_density(sg);
  AtomicFile map(join_path(dir_, "shell_sensor_map.csv"));
  // The mean square of the high-passed signal by the sensors' fixed-frame angle; smoothed with
  // shell_sensor_smoothing_sigma_deg (summary.json).
  map << "theta_deg,vibration_ms_N2,vibration_ms_smoothed_N2\n";
  for (int i = 0; i < energy_.whole.bins(); ++i) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.2f,%.6g,%.6g\n", energy_.whole.center_deg(i), per_bin_time > 0 ? energy_.whole.sums()[size_t(i)] / per_bin_time : 0.0,
                  per_bin_time > 0 ? sm[size_t(i)] * s_.bin_deg / per_bin_time : 0.0);
    map << buf;
  }
  map.commit();
}

void ShellSensor::save(StateWriter& w) const {
  w.put("sensor.force_N", force_);
  w.put("sensor.prev_force_N", prev_force_);
  w.put("sensor.filtered_N", y_);
  w.put("sensor.started", started_);
  energy_.save(w, "sensor.blocks");
  w.put("sensor.block_t0_s", clock_.start_s);
  w.put("sensor.window_s", window_s_);
  save_open_file(w, "sensor.shell_sensor_csv", csv_);
}

void ShellSensor::resume(const RunContext& ctx, const Frame& f, StateReader& r) {
  begin(ctx, f);
  const auto n = (long long)s_.sensors;
  r.get("sensor.force_N", force_, n);
  r.get("sensor.prev_force_N", prev_force_, n);
  r.get("sensor.filtered_N", y_, n);
  r.get("sensor.started", started_);
  energy_.restore(r, "sensor.blocks");
  r.get("sensor.block_t0_s", clock_.start_s);
  r.get("sensor.window_s", window_s_);
  resume_open_file(r, "sensor.shell_sensor_csv", csv_);
}

}  // namespace millsim
