#include "observe/shell_vibration.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include <iostream>
#include <sstream>

#include "scene/automatic_values.h"
#include "scene/shell_angle.h"
#include "theory/theory.h"
#include "util/error.h"
#include "util/format.h"
#include "util/plot.h"

namespace millsim {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

double sample_rate(const ShellVibrationSettings& s) { return s.sample_rate_hz > 0 ? s.sample_rate_hz : 2.5 * s.shell.ceiling_hz; }

/// A vertical line at angle `deg` (skipped when not finite) in the map panel, with its label in the key.
void mark(std::ostringstream& g, int& n, double deg, const char* colour, const char* dash, const std::string& label) {
  if (!std::isfinite(deg)) return;
  ++n;
  g << ", " << format_number("%.3f", wrap_deg(deg)) << ",t with lines lw 2 dt " << dash << " lc rgb '" << colour << "' title '" << label
    << "'";
}

}  // namespace

void plot_shell_vibration(const std::string& dir, const ShellVibrationSettings& s, const ShellFigureMarks& m) {
  if (!gnuplot_available()) {
    std::cerr << "millsim: shell_vibration.png skipped: gnuplot not found (install the Debian package gnuplot-nox)\n";
    return;
  }
  std::ostringstream g;
  g << gnuplot_png_terminal(1000, 1050) << "set output outfile\nset datafile separator ','\nset termoption noenhanced\n"
    << "set multiplot layout 3,1 title 'Shell vibration: " << s.sensors << " accelerometers turning with the shell, band " << s.band_low_hz
    << "-" << s.band_high_hz << " Hz'\nset grid\nset key outside right top vertical\nset lmargin 12\nset rmargin 34\n"
    // 1: sensor 0's signal over the first signal_s of the window.
    << "set xlabel 't (s)'\nset ylabel 'radial acceleration (m/s²)'\nset title 'sensor 0 (on the material line at C at t = 0)'\n"
    << "plot 'shell_vibration.csv' using 't_s':'a_0_m_s2' with lines lw 1 lc rgb '#aaaaaa' title 'raw', "
    << "'' using 't_s':'y_0_m_s2' with lines lw 1 lc rgb '#1f77b4' title 'band-passed'\n"
    // 2: the sensors' mean spectrum, the band shaded.
    << "set xlabel 'frequency (Hz)'\nset ylabel 'PSD ((m/s²)²/Hz)'\nset logscale y\nset format y '%.0e'\nset title 'spectrum, mean of the sensors (Welch)'\n"
    << "set xrange [0:" << s.shell.ceiling_hz << "]\nset object 1 rect from " << s.band_low_hz << ", graph 0 to " << s.band_high_hz
    << ", graph 1 fc rgb '#e8f0ff' fs solid noborder behind\n"
    << "plot 'shell_vibration_psd.csv' using 'f_hz':'psd_mean_m2_s4_hz' with lines lw 1.5 lc rgb '#1f77b4' title 'radial acceleration'\n"
    << "unset object 1\nunset logscale y\nset format y '%g'\nset autoscale x\n"
    // 3: the RMS map by the fixed-frame angle and the other readings of the run.
    << "set xlabel 'θ from C in the rotation direction (°, fixed frame)'\nset ylabel 'band RMS (m/s²)'\nset xrange [0:360]\n"
    << "set xtics 30\nset title 'band-passed RMS by the sensor angle'\n";
  // The vertical marks are parametric lines (x = const, y = t) up to the map's maximum: plot the map first
  // once to learn it (stats), then draw.
  g << "stats 'shell_vibration_map.csv' using 'rms_m_s2' nooutput\nset parametric\nset trange [0:STATS_max * 1.05]\n"
    << "set yrange [0:STATS_max * 1.05]\n"
    << "plot 'shell_vibration_map.csv' using 'theta_deg':'rms_m_s2' with points pt 7 ps 0.4 lc rgb '#aaaaaa' title 'by bin', "
    << "'' using 'theta_deg':'rms_smoothed_m_s2' with lines lw 2 lc rgb '#1f77b4' title 'smoothed'";
  int n = 0;
  mark(g, n, m.vibration_peak_deg, "#d62728", "1", "vibration peak " + theta_text(m.vibration_peak_deg) + "°");
  mark(g, n, m.theory_deg, "#000000", "2", "theory θ " + theta_text(m.theory_deg) + "°");
  mark(g, n, m.theta_b_deg, "#2ca02c", "3", "θ_B (median) " + theta_text(m.theta_b_deg) + "°");
  mark(g, n, m.shell_impact_peak_deg, "#ff7f0e", "4", "shell-impact peak " + theta_text(m.shell_impact_peak_deg) + "°");
  g << "\nunset multiplot\n";
  try {
    run_gnuplot(dir, "shell_vibration.png", g.str());
  } catch (const RunError& e) {
    std::cerr << "millsim: shell_vibration.png skipped: " << e.what() << "\n";
  }
}

ShellVibrationSettings shell_vibration_settings(const Scene& sc) {
  ShellVibrationSettings s;
  const ShellSpec& h = sc.mill.shell;
  const VibrationSpec& v = sc.outputs.vibration;
  const double thickness = shell_thickness_m(sc);  // m
  s.shell.radius_m = sc.mill.radius_m + 0.5 * thickness;
  s.shell.length_m = sc.mill.length_m;
  s.shell.thickness_m = thickness;
  s.shell.modulus_Pa = h.modulus_Pa;
  s.shell.poisson = h.poisson;
  s.shell.density_kg_m3 = h.density_kg_m3;
  s.shell.added_mass_kg_m2 = h.liner_mass_kg_m2;
  s.shell.damping_ratio = h.damping_ratio;
  s.shell.ceiling_hz = v.ceiling_hz;
  s.load = v.load;
  s.slice_centre_m = v.slice_at * sc.mill.length_m;
  s.sample_rate_hz = v.sample_rate_hz;
  s.sensors = v.sensors;
  s.band_low_hz = v.band_low_hz;
  s.band_high_hz = v.band_high_hz;
  s.bin_deg = v.bin_deg;
  s.smoothing_sigma_deg = v.smoothing_sigma_deg;
  s.block_s = v.block_s;
  s.signal_s = v.signal_s;
  s.psd_segment = v.psd_segment;
  return s;
}

int ShellVibration::steps_per_sample(const ShellVibrationSettings& s, double dt_s) {
  return std::max(1, static_cast<int>(std::lround(1.0 / (sample_rate(s) * dt_s))));
}

void ShellVibration::check_step(const ShellVibrationSettings& s, double dt_s) {
  const double ceiling = s.shell.ceiling_hz;
  const double interval = steps_per_sample(s, dt_s) * dt_s;
  if (!(interval <= 0.5 / ceiling))
    throw InputError("outputs.vibration.ceiling_hz: " + num(ceiling) + " Hz needs a sample interval of at most 1 / (2 ceiling) = " +
                     num(0.5 / ceiling) + " s; the engine's step " + num(dt_s) + " s and outputs.vibration.sample_rate_hz = " +
                     num(sample_rate(s)) + " Hz give " + num(interval) + " s; allowed: a lower ceiling, a higher sample rate or a step <= " +
                     num(0.5 / ceiling) + " s");
  if (!(s.band_low_hz > 0 && s.band_low_hz < s.band_high_hz && s.band_high_hz <= ceiling))
    throw InputError("outputs.vibration.band_low_hz / band_high_hz: " + num(s.band_low_hz) + " - " + num(s.band_high_hz) +
                     " Hz; allowed: 0 < band_low_hz < band_high_hz <= ceiling_hz = " + num(ceiling) + " Hz");
}

void ShellVibration::begin(const RunContext& ctx, const Frame&) {
  check_step(s_, ctx.engine.dt_s);
  scene_ = &ctx.scene;
  dir_ = ctx.out_dir;
  modes_ = std::make_unique<ShellModes>(s_.shell, "mill.shell");
  steps_per_sample_ = steps_per_sample(s_, ctx.engine.dt_s);
  sample_dt_s_ = steps_per_sample_ * ctx.engine.dt_s;
  response_ = std::make_unique<ModalResponse>(*modes_, sample_dt_s_);
  const double centre = s_.slice_centre_m >= 0 ? s_.slice_centre_m : 0.5 * s_.shell.length_m;
  load_ = std::make_unique<ShellLoad>(*modes_, s_.load, ctx.scene.run.slice_length_m, centre);
  std::vector<double> ax, cn, sn;
  modes_->axial_factors(centre, ax);
  sensor_shape_.clear();
  for (int k = 0; k < s_.sensors; ++k) {
    modes_->angular_factors(2 * std::numbers::pi * k / s_.sensors, cn, sn);
    std::vector<double> shape;
    for (const ShellMode& m : modes_->modes()) shape.push_back(ax[m.m] * (m.sine ? sn[m.n] : cn[m.n]));
    sensor_shape_.push_back(std::move(shape));
  }
  const double rate = 1 / sample_dt_s_;
  filters_.assign(size_t(s_.sensors), BandFilter(s_.band_low_hz, s_.band_high_hz, rate));
  psd_.assign(size_t(s_.sensors), WelchPsd(s_.psd_segment, rate));
  energy_ = moment4_ = BlockedHistogram(s_.bin_deg);
  clock_ = BlockClock{s_.block_s};
  force_.assign(modes_->modes().size(), 0.0);
  if (!dir_.empty()) {
    // The first signal_s of the statistics window, every sample: t_s, then per sensor k its fixed-frame angle
    // theta_k_deg (from C in the rotation direction), its radial acceleration a_k_m_s2 (outward) and the
    // band-passed y_k_m_s2.
    csv_ = std::make_unique<AtomicFile>(join_path(dir_, "shell_vibration.csv"));
    *csv_ << "t_s";
    for (int k = 0; k < s_.sensors; ++k) *csv_ << ",theta_" << k << "_deg,a_" << k << "_m_s2,y_" << k << "_m_s2";
    *csv_ << "\n";
  }
}

void ShellVibration::observe(const Frame& f) {
  if (f.time_s < 0) return;  // settling: the drum at rest, the shell model starts with the rotation
  const double drum = f.drum_angle_rad;
  for (const WallContact& c : f.wall_contacts) {
    if (c.wall != WallKind::Shell) continue;
    const double rho = std::hypot(c.point_m.y(), c.point_m.z());
    if (!(rho > 0)) continue;
    // The impulse on the shell is minus the particle's; its outward radial component.
    const Eigen::Vector3d J = c.normal_impulse_Ns * c.normal + c.tangential_impulse_Ns;
    const double radial = -(J.y() * c.point_m.y() + J.z() * c.point_m.z()) / rho;
    const double phi = shell_theta_deg(c.point_m.y(), c.point_m.z()) / kDeg - drum;  // the shell's own angle
    load_->add(c.point_m.x(), phi, radial);
  }
  if (++steps_in_sample_ < steps_per_sample_) return;
  steps_in_sample_ = 0;
  sample(f);
}

void ShellVibration::sample(const Frame& f) {
  load_->project(sample_dt_s_, force_);
  response_->step(force_);
  const auto& acc = response_->acceleration_m_s2();
  const bool window = in_statistics_window(*scene_, f.time_s);
  if (window && !std::isfinite(clock_.start_s)) signal_t0_ = f.time_s - sample_dt_s_;
  if (window && clock_.step(f.time_s, sample_dt_s_)) energy_.close_block(), moment4_.close_block();
  const bool write = csv_ && window && f.time_s - signal_t0_ <= s_.signal_s;
  if (write) *csv_ << format_number("%.6f", f.time_s);
  const double drum_deg = f.drum_angle_rad * kDeg;
  for (int k = 0; k < s_.sensors; ++k) {
    const std::vector<double>& shape = sensor_shape_[size_t(k)];
    double a = 0;
    for (size_t i = 0; i < shape.size(); ++i) a += acc[i] * shape[i];
    const double y = filters_[size_t(k)](a);
    if (!window) continue;
    const double th = wrap_deg(360.0 * k / s_.sensors + drum_deg);
    energy_.add(th, y * y * sample_dt_s_);
    moment4_.add(th, y * y * y * y * sample_dt_s_);
    psd_[size_t(k)].add(a);
    sum_raw2_ += a * a * sample_dt_s_;
    sum_band2_ += y * y * sample_dt_s_;
    if (write) {
      char buf[96];
      std::snprintf(buf, sizeof buf, ",%.3f,%.6g,%.6g", th, a, y);
      *csv_ << buf;
    }
  }
  if (write) *csv_ << "\n";
  if (window) window_s_ += sample_dt_s_;
}

ShellPeak ShellVibration::peak() const { return energy_.peak(s_.smoothing_sigma_deg); }
ShellPeak ShellVibration::peak4() const { return moment4_.peak(s_.smoothing_sigma_deg); }

void ShellVibration::finish(Measurements& j, bool) {
  const ShellPeak p = peak();
  const double sensor_time = window_s_ * s_.sensors;
  j.put_count("vibration_modes", static_cast<long long>(modes_->modes().size()));
  j.put_number("vibration_sample_rate_hz", 1 / sample_dt_s_);
  j.put_number("vibration_rms_m_s2", sensor_time > 0 ? std::sqrt(sum_raw2_ / sensor_time) : NAN);
  j.put_number("vibration_band_rms_m_s2", sensor_time > 0 ? std::sqrt(sum_band2_ / sensor_time) : NAN);
  j.put_number("theta_peak_vibration_deg", p.peak.found ? p.peak.theta_deg : NAN, p.se_deg, p.blocks);
  j.put_number("theta_peak_vibration_width_deg", p.peak.found ? p.peak.width_deg : NAN, p.width_se_deg, p.blocks);
  j.put_number("theta_peak_vibration_width_se_deg", p.peak.found ? p.width_se_deg : NAN);
  j.put_number("theta_peak_vibration_se_deg", p.se_deg);
  const ShellPeak q = peak4();
  j.put_number("theta_peak_vibration4_deg", q.peak.found ? q.peak.theta_deg : NAN, q.se_deg, q.blocks);
  j.put_number("theta_peak_vibration4_se_deg", q.se_deg);
  j.put_number("theta_peak_vibration4_width_deg", q.peak.found ? q.peak.width_deg : NAN, q.width_se_deg, q.blocks);
  j.put_number("theta_peak_vibration4_width_se_deg", q.peak.found ? q.width_se_deg : NAN);
  if (dir_.empty()) return;
  csv_->commit();
  // The band-passed RMS acceleration by the sensors' fixed-frame angle, raw and smoothed (sigma
  // smoothing_sigma_deg); each bin's time is the sensors' time in it (they sweep every angle equally).
  const double per_bin_time = sensor_time * s_.bin_deg / 360.0;
  // The fourth moment as its fourth root ((m/s^2): the same scale as the RMS for a steady signal, larger where
  // the signal is impulsive).
  const auto sm = energy_.whole.smoothed_density(s_.smoothing_sigma_deg);
  const auto sm4 = moment4_.whole.smoothed_density(s_.smoothing_sigma_deg);
  auto root = [&](double sum, double r) { return per_bin_time > 0 ? std::pow(std::max(0.0, sum) / per_bin_time, 1.0 / r) : 0.0; };
  AtomicFile map(join_path(dir_, "shell_vibration_map.csv"));
  map << "theta_deg,rms_m_s2,rms_smoothed_m_s2,m4_root_m_s2,m4_root_smoothed_m_s2\n";
  for (int i = 0; i < energy_.whole.bins(); ++i) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.2f,%.6g,%.6g,%.6g,%.6g\n", energy_.whole.center_deg(i), root(energy_.whole.sums()[size_t(i)], 2),
                  root(sm[size_t(i)] * s_.bin_deg, 2), root(moment4_.whole.sums()[size_t(i)], 4), root(sm4[size_t(i)] * s_.bin_deg, 4));
    map << buf;
  }
  map.commit();
  // One-sided power spectral density of each sensor's radial acceleration (Welch, Hann, half overlap).
  AtomicFile psd(join_path(dir_, "shell_vibration_psd.csv"));
  psd << "f_hz";
  for (int k = 0; k < s_.sensors; ++k) psd << ",psd_" << k << "_m2_s4_hz";
  psd << ",psd_mean_m2_s4_hz\n";
  std::vector<std::vector<double>> spectra;
  for (const WelchPsd& w : psd_) spectra.push_back(w.psd());
  for (int b = 0; !spectra.empty() && b < static_cast<int>(spectra[0].size()); ++b) {
    psd << format_number("%.3f", psd_[0].frequency_hz(b));
    double mean = 0;
    for (const auto& sp : spectra) psd << "," << format_number("%.6g", sp[size_t(b)]), mean += sp[size_t(b)];
    psd << "," << format_number("%.6g", mean / double(spectra.size())) << "\n";
  }
  psd.commit();
  have_spectra_ = !spectra.empty() && !spectra[0].empty();
}

void ShellVibration::after_finish(const Measurements& j, bool partial) {
  // The figure, for a run that finished with spectra to draw (a partial run's figure would look whole).
  // The peak and the spectra as finish() computed and wrote them (the summary's, have_spectra_).
  if (dir_.empty() || partial || !have_spectra_ || !(window_s_ > 0)) return;
  ShellFigureMarks marks;
  marks.vibration_peak_deg = j.number("theta_peak_vibration_deg");
  marks.theory_deg = theory_at_fill(*scene_, scene_->coal.present ? scene_->coal.fill_fraction : 0.0, CosAlphaRounding::Exact).theta_deg;
  marks.theta_b_deg = j.number("theta_B_median_deg");
  marks.shell_impact_peak_deg = j.number("theta_peak_shell_deg");
  plot_shell_vibration(dir_, s_, marks);
}

void ShellVibration::save(StateWriter& w) const {
  w.put("vibration.modal_state", response_->state());
  w.put("vibration.load_grid", load_->grid());
  w.put("vibration.steps_in_sample", std::int64_t(steps_in_sample_));
  std::vector<double> filt;
  for (const BandFilter& b : filters_)
    for (double v : b.state()) filt.push_back(v);
  w.put("vibration.filters", filt);
  for (size_t k = 0; k < psd_.size(); ++k) w.put(("vibration.psd" + std::to_string(k)).c_str(), psd_[k].state());
  energy_.save(w, "vibration.blocks");
  moment4_.save(w, "vibration.blocks4");
  w.put("vibration.scalars", std::vector<double>{clock_.start_s, window_s_, signal_t0_, sum_raw2_, sum_band2_});
  save_open_file(w, "vibration.shell_vibration_csv", csv_);
}

void ShellVibration::resume(const RunContext& ctx, const Frame& f, StateReader& r) {
  begin(ctx, f);
  std::vector<double> v;
  r.get("vibration.modal_state", v, static_cast<long long>(3 * modes_->modes().size()));
  response_->set_state(v);
  r.get("vibration.load_grid", v, static_cast<long long>(load_->grid().size()));
  load_->set_grid(v);
  std::int64_t steps = 0;
  r.get("vibration.steps_in_sample", steps);
  if (steps < 0 || steps >= steps_per_sample_) r.fail("vibration.steps_in_sample", "outside the sample interval");
  steps_in_sample_ = static_cast<int>(steps);
  r.get("vibration.filters", v, 8LL * s_.sensors);
  for (size_t k = 0; k < filters_.size(); ++k) {
    std::array<double, 8> st;
    std::copy(v.begin() + 8 * k, v.begin() + 8 * k + 8, st.begin());
    filters_[k].set_state(st);
  }
  for (size_t k = 0; k < psd_.size(); ++k) {
    r.get(("vibration.psd" + std::to_string(k)).c_str(), v);
    try {
      psd_[k].set_state(v);
    } catch (const std::invalid_argument& e) {
      r.fail("vibration.psd", e.what());
    }
  }
  energy_.restore(r, "vibration.blocks");
  moment4_.restore(r, "vibration.blocks4");
  r.get("vibration.scalars", v, 5);
  clock_.start_s = v[0], window_s_ = v[1], signal_t0_ = v[2], sum_raw2_ = v[3], sum_band2_ = v[4];
  resume_open_file(r, "vibration.shell_vibration_csv", csv_);
}

}  // namespace millsim
