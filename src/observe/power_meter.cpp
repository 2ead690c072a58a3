#include "observe/power_meter.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "util/error.h"
#include "util/output.h"
#include "util/plot.h"
#include "util/stats.h"

namespace millsim {
namespace {

/// timeseries.png from timeseries.csv (beside it, with its script timeseries.gp): slice power, drum torque
/// beside the gravity torque of the charge, and kinetic energy against time, three panels on one time axis,
/// settling (t < 0) shaded and the statistics window's start marked. Without gnuplot, or when it fails,
/// a note on stderr: the run's other outputs do not depend on the figure.
void plot_timeseries(const Scene& scene, const std::string& dir) {
  if (!gnuplot_available()) {
    std::cerr << "millsim: timeseries.png skipped: gnuplot not found (install the Debian package gnuplot-nox)\n";
    return;
  }
  // The axis starts at the first row: -run.settle_s, 0 from a settled bed, later for a run that continues a
  // turning charge (run.bed a frame at t > 0). Fewer than two rows make no plot.
  std::ifstream csv(join_path(dir, "timeseries.csv"));
  std::string header, first, second;
  if (!std::getline(csv, header) || !std::getline(csv, first) || !std::getline(csv, second)) {
    std::cerr << "millsim: timeseries.png skipped: timeseries.csv has fewer than two rows\n";
    return;
  }
  std::ostringstream g;
  const double t_first = std::strtod(first.c_str(), nullptr), t1 = scene.run.duration_s, ts = scene.run.startup_s;
  const double t0 = std::max(scene.start_time_s(), t_first - scene.outputs.timeseries_every_s);  // the run's first frame. s
  std::string title = scene.title.empty() ? scene.name : scene.title;
  for (size_t k = title.find('\''); k != std::string::npos; k = title.find('\'', k + 2)) title.insert(k, 1, '\'');  // gnuplot's '' in '...'
  g << gnuplot_png_terminal(1000, 900) << "set output outfile\nset datafile separator ','\nset termoption noenhanced\n"
    << "set multiplot layout 3,1 title '" << title << ": the simulated slice of " << scene.run.slice_length_m << " m ("
    << (t0 < 0 ? "grey: settling; " : "") << "dashed: the statistics window starts)'\n"
    << "set grid\nset key outside right top vertical\nset lmargin 12\nset rmargin 31\nset xrange [" << t0 << ":" << t1 << "]\n";
  if (t0 < 0) g << "set object 1 rect from " << t0 << ", graph 0 to 0, graph 1 fc rgb '#eeeeee' fs solid noborder behind\n";
  g << "set arrow 1 from " << ts << ", graph 0 to " << ts << ", graph 1 nohead dt 2 lc rgb '#555555'\n"
    << "set format x ''\nset xlabel ''\n"
    << "set ylabel 'power (W)'\nplot 'timeseries.csv' using 't_s':'slice_power_W' with lines lw 1.5 lc rgb '#1f77b4' "
    << "title 'drum power (interval mean)'\n"
    << "set ylabel 'torque (N m)'\nplot 'timeseries.csv' using 't_s':'torque_Nm' with lines lw 1.5 lc rgb '#d62728' "
    << "title 'on the drum (interval mean)', "
    << "'' using 't_s':'gravity_torque_Nm' with lines lw 1 lc rgb '#7f7f7f' title 'gravity on the charge'\n"
    << "set format x '%g'\nset xlabel 't (s; rotation from t = 0)'\n"
    << "set ylabel 'kinetic energy (J)'\nplot 'timeseries.csv' using 't_s':'kinetic_J' with lines lw 1.5 lc rgb '#2ca02c' title 'charge'\n"
    << "unset multiplot\n";
  try {
    run_gnuplot(dir, "timeseries.png", g.str());
  } catch (const RunError& e) {
    std::cerr << "millsim: timeseries.png skipped: " << e.what() << "\n";
  }
}

}  // namespace

void PowerMeter::begin(const RunContext& ctx, const Frame& initial) {
  scene_ = &ctx.scene;
  const ChargeSums s = charge_sums(initial, scene_->run.gravity_m_s2);
  prev_gravity_torque_ = s.gravity_torque_x;
  cur_ = Interval{initial.time_s, 0, 0, 0, s.angular_momentum_x};
  row_clock_ = SimClock(initial.time_s + scene_->outputs.timeseries_every_s, scene_->outputs.timeseries_every_s);
  block_len_s_ = 0.25 * 2 * M_PI / scene_->mill.speed_rad_s;
  dir_ = ctx.out_dir;
  if (!ctx.out_dir.empty()) {
    csv_ = std::make_unique<AtomicFile>(join_path(ctx.out_dir, "timeseries.csv"));
    *csv_ << "t_s,drum_angle_deg,torque_Nm,slice_power_W,gravity_torque_Nm,dLdt_Nm,balance_residual_Nm,kinetic_J,potential_J,"
             "com_y_m,com_z_m,max_overlap_rel\n";
  }
}

void PowerMeter::observe(const Frame& f) {
  const ChargeSums s = charge_sums(f, scene_->run.gravity_m_s2);
  const double dt = f.dt_s;
  // The gravity torque acting during the step is that of the positions at its start.
  const double g_torque = prev_gravity_torque_;
  prev_gravity_torque_ = s.gravity_torque_x;
  cur_.time += dt;
  cur_.torque_int += f.drum_torque_Nm * dt;
  cur_.gravity_int += g_torque * dt;

  // Statistics window: the step belongs to it when it starts at or after startup_s.
  if (in_statistics_window(*scene_, f.time_s - dt + 1e-12)) {
    if (!window_open_) {
      window_open_ = true;
      L_window0_ = L_last_;
    }
    window_time_ += dt;
    torque_int_ += f.drum_torque_Nm * dt;
    gravity_int_ += g_torque * dt;
    kinetic_sum_ += s.kinetic_J;
    com_y_sum_ += s.com_m.y();
    com_z_sum_ += s.com_m.z();
    ++window_steps_;
    block_time_ += dt;
    block_torque_int_ += f.drum_torque_Nm * dt;
    if (block_time_ >= block_len_s_ - 0.5 * dt) {
      block_torque_.push_back(block_torque_int_ / block_time_);
      block_time_ = block_torque_int_ = 0;
    }
  }
  L_last_ = s.angular_momentum_x;
  last_time_ = f.time_s;
  if (row_clock_.tick(f.time_s)) close_interval(f, s);
}

void PowerMeter::close_interval(const Frame& f, const ChargeSums& s) {
  if (cur_.time <= 0) return;
  const double torque = cur_.torque_int / cur_.time;
  const double gravity = cur_.gravity_int / cur_.time;
  const double dLdt = (s.angular_momentum_x - cur_.L0) / cur_.time;
  const double residual = torque - (gravity - dLdt);
  if (f.time_s > scene_->run.startup_s && std::abs(gravity) > 0)
    max_interval_error_ = std::max(max_interval_error_, std::abs(residual) / std::abs(gravity));
  if (csv_) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "%.5f,%.3f,%.6g,%.6g,%.6g,%.6g,%.4g,%.6g,%.6g,%.5f,%.5f,%.4f\n", f.time_s, f.drum_angle_rad * 180 / M_PI, torque,
                  torque * f.drum_speed_rad_s, gravity, dLdt, residual, s.kinetic_J, s.potential_J, s.com_m.y(), s.com_m.z(), f.max_overlap_rel);
    *csv_ << buf;
  }
  cur_ = Interval{f.time_s, 0, 0, 0, s.angular_momentum_x};
}

double PowerMeter::balance_rel_error() const {
  if (window_time_ <= 0) return 0;
  const double torque = torque_int_ / window_time_;
  const double gravity = gravity_int_ / window_time_;
  const double dLdt = (L_last_ - L_window0_) / window_time_;
  return std::abs(torque - (gravity - dLdt)) / std::max(std::abs(gravity), 1e-300);
}

void PowerMeter::finish(Measurements& j, bool partial) {
  const double L_slice = scene_->run.slice_length_m;
  const double omega = scene_->mill.speed_rad_s;
  const double torque = mean_torque_Nm();
  const double power_per_m = torque * omega / L_slice;
  j.put_number("statistics_window_s", window_time_);
  j.put_number("revolutions", window_time_ * omega / (2 * M_PI));
  // Sampling spread of the mean power: standard error of quarter-revolution block means (blocks this
  // long are nearly independent: the torque's autocorrelation decays within a fraction of a turn).
  const std::int64_t nb = std::int64_t(block_torque_.size());
  const double torque_se = block_mean_se(block_torque_);
  const double power_se = torque_se * omega / L_slice;  // W/m
  const double kW_per_W_per_m = scene_->mill.length_m / 1000.0;
  j.put_count("power_blocks", nb);
  j.put_number("power_W_per_m_stderr", power_se);
  j.put_number("torque_Nm", torque, torque_se, nb);
  j.put_number("gravity_torque_Nm", window_time_ > 0 ? gravity_int_ / window_time_ : 0.0);
  j.put_number("power_W_per_m", power_per_m, power_se, nb);
  j.put_number("power_kW_full_mill", power_per_m * kW_per_W_per_m, power_se * kW_per_W_per_m, nb);
  j.put_number("torque_balance_rel_error", balance_rel_error());
  j.put_number("torque_balance_max_interval_rel_error", max_interval_error_);
  j.put_number("kinetic_J_mean", window_steps_ ? kinetic_sum_ / window_steps_ : 0.0, NAN, window_steps_);
  j.put_number("com_y_m", window_steps_ ? com_y_sum_ / window_steps_ : 0.0, NAN, window_steps_);
  j.put_number("com_z_m", window_steps_ ? com_z_sum_ / window_steps_ : 0.0, NAN, window_steps_);
  (void)partial;
  if (!csv_) return;
  csv_->commit();
  plot_timeseries(*scene_, dir_);
}

void PowerMeter::save(StateWriter& w) const {
  w.put("power.prev_gravity_torque_Nm", prev_gravity_torque_);
  w.put("power.interval", cur_);
  w.put("power.row_clock", row_clock_);
  w.put("power.window_open", window_open_);
  for (double v : {window_time_, torque_int_, gravity_int_, L_window0_, L_last_, kinetic_sum_, com_y_sum_, com_z_sum_, max_interval_error_, last_time_,
                   block_time_, block_torque_int_})
    w.put("power.sum", v);
  w.put("power.window_steps", window_steps_);
  w.put("power.block_torque_Nm", block_torque_);
  save_open_file(w, "power.timeseries_csv", csv_);
}

void PowerMeter::resume(const RunContext& ctx, const Frame& f, StateReader& r) {
  begin(ctx, f);
  r.get("power.prev_gravity_torque_Nm", prev_gravity_torque_);
  r.get("power.interval", cur_);
  r.get("power.row_clock", row_clock_);
  r.get("power.window_open", window_open_);
  for (double* v : {&window_time_, &torque_int_, &gravity_int_, &L_window0_, &L_last_, &kinetic_sum_, &com_y_sum_, &com_z_sum_, &max_interval_error_,
                    &last_time_, &block_time_, &block_torque_int_})
    r.get("power.sum", *v);
  r.get("power.window_steps", window_steps_);
  r.get("power.block_torque_Nm", block_torque_);
  resume_open_file(r, "power.timeseries_csv", csv_);
}

}  // namespace millsim
