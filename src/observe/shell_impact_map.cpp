#include "observe/shell_impact_map.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "scene/shell_angle.h"
#include "util/format.h"
#include "util/output.h"
#include "util/plot.h"

namespace millsim {

void ShellImpactMap::begin(const RunContext& ctx, const Frame& initial) {
  scene_ = &ctx.scene;
  dir_ = ctx.out_dir;
  for (AngularHistogram* h : {&count_, &impulse_, &count_rot_, &energy_rot_, &impulse_rot_, &charge_count_}) *h = AngularHistogram(s_.bin_deg);
  energy_ = charge_energy_ = BlockedHistogram(s_.bin_deg);
  clock_ = BlockClock{s_.block_s};
  flights_ = run_or_own_flights(ctx, own_flights_);
  prev_v_ = initial.velocity_m_s;
  prev_touch_.assign(initial.size(), 0);
  touch_.assign(initial.size(), 0);
  for (const auto& c : initial.wall_contacts)
    if (c.wall == WallKind::Shell) prev_touch_[size_t(c.particle)] = 1;
  have_prev_ = true;
}

void ShellImpactMap::observe(const Frame& f) {
  if (own_flights_) own_flights_->observe(f);
  std::fill(touch_.begin(), touch_.end(), 0);
  const bool window = in_statistics_window(*scene_, f.time_s);
  const double w = f.drum_speed_rad_s;                      // rad/s; the drum's vector is (-w, 0, 0)
  const double drum_deg = f.drum_angle_rad * 180.0 / M_PI;  // deg
  if (window) {
    if (clock_.step(f.time_s, f.dt_s)) energy_.close_block(), charge_energy_.close_block();
    window_s_ += f.dt_s;
  }
  const auto& mass = f.props->mass_kg;
  for (const auto& c : f.wall_contacts) {
    if (c.wall != WallKind::Shell) continue;
    const size_t i = size_t(c.particle);
    const bool onset = !prev_touch_[i] && !touch_[i];
    touch_[i] = 1;
    if (!window) continue;
    const double th = shell_theta_deg(c.point_m.y(), c.point_m.z());
    const double th_rot = wrap_deg(th - drum_deg);
    impulse_.add(th, c.normal_impulse_Ns);
    impulse_rot_.add(th_rot, c.normal_impulse_Ns);
    if (!onset) continue;
    // Approach speed relative to the shell surface, whose velocity at r is (-w, 0, 0) x r = (0, w z, -w y).
    const Eigen::Vector3d v_wall(0, w * c.point_m.z(), -w * c.point_m.y());
    const double vn = -(prev_v_[i] - v_wall).dot(c.normal);
    if (!(vn >= s_.min_approach_m_s)) continue;
    const double e = 0.5 * mass[i] * vn * vn;  // J
    ++impacts_;
    count_.add(th, 1), energy_.add(th, e);
    count_rot_.add(th_rot, 1), energy_rot_.add(th_rot, e);
  }
  // Flights that ended on the charge below the axis, attributed to B (the paper's construction).
  const auto& fl = flights_->flights();
  for (; flights_seen_ < fl.size(); ++flights_seen_) {
    const Flight& x = fl[flights_seen_];
    if (!x.lands_below_axis || x.first_contact_wall || !in_statistics_window(*scene_, x.t_D_s)) continue;
    ++charge_impacts_;
    charge_count_.add(x.theta_B_deg, 1), charge_energy_.add(x.theta_B_deg, x.impact_energy_J);
  }
  std::swap(prev_touch_, touch_);
  prev_v_ = f.velocity_m_s;
  last_t_ = f.time_s;
}

ShellPeak ShellImpactMap::direct_peak() const { return energy_.peak(s_.smoothing_sigma_deg); }
ShellPeak ShellImpactMap::charge_peak() const { return charge_energy_.peak(s_.smoothing_sigma_deg); }

void ShellImpactMap::finish(Measurements& j, bool) {
  const ShellPeak d = direct_peak(), c = charge_peak();
  const ShellPeak load{find_angular_peak(impulse_.smoothed_density(s_.smoothing_sigma_deg), s_.bin_deg), NAN, 0};
  j.put_count("shell_impacts", std::int64_t(impacts_));
  j.put_number("shell_impact_energy_J", energy_.whole.total(), NAN, std::int64_t(impacts_));
  j.put_number("shell_impact_min_approach_m_s", s_.min_approach_m_s);
  j.put_number("shell_impact_smoothing_sigma_deg", s_.smoothing_sigma_deg);
  j.put_number("shell_impact_window_s", window_s_);
  j.put_number("theta_peak_shell_deg", d.peak.found ? d.peak.theta_deg : NAN, d.se_deg, d.blocks);
  j.put_number("theta_peak_width_deg", d.peak.found ? d.peak.width_deg : NAN, d.width_se_deg, d.blocks);
  j.put_number("theta_peak_width_se_deg", d.peak.found ? d.width_se_deg : NAN);
  j.put_number("theta_peak_shell_se_deg", d.se_deg);
  j.put_count("theta_peak_blocks", d.blocks);
  j.put_count("charge_impacts", std::int64_t(charge_impacts_));
  j.put_number("theta_peak_charge_deg", c.peak.found ? c.peak.theta_deg : NAN, c.se_deg, c.blocks);
  j.put_number("theta_peak_charge_width_deg", c.peak.found ? c.peak.width_deg : NAN, c.width_se_deg, c.blocks);
  j.put_number("theta_peak_charge_width_se_deg", c.peak.found ? c.width_se_deg : NAN);
  j.put_number("theta_peak_charge_se_deg", c.se_deg);
  j.put_number("theta_peak_load_deg", load.peak.found ? load.peak.theta_deg : NAN);
  if (dir_.empty()) return;

  // Densities per second of the window and per metre of mill length.
  const double norm = window_s_ > 0 ? 1.0 / (window_s_ * scene_->run.slice_length_m) : 0.0;
  const double sg = s_.smoothing_sigma_deg;
  const auto ed = energy_.whole.smoothed_density(sg), cd = charge_energy_.whole.smoothed_density(sg), er = energy_rot_.smoothed_density(sg),
             ld = impulse_.smoothed_density(sg);
  // theta: shell angle from C in the rotation direction; *_rot: the shell's rotating frame (theta - drum
  // angle); densities smoothed (shell_impact_smoothing_sigma_deg), per s of the window (shell_impact_window_s)
  // and per m of mill length; both in summary.json (docs/outputs.md).
  AtomicFile csv(join_path(dir_, "shell_impacts.csv"));
  csv << "theta_deg,impacts,impact_energy_J,impact_energy_density_W_per_deg_m,normal_impulse_Ns,load_density_N_per_deg_m,impacts_rot,"
         "impact_energy_rot_J,impact_energy_density_rot_W_per_deg_m,normal_impulse_rot_Ns,charge_impacts,charge_impact_energy_J,"
         "charge_energy_density_W_per_deg_m\n";
  for (int i = 0; i < energy_.whole.bins(); ++i) {
    char buf[512];
    const size_t k = size_t(i);
    std::snprintf(buf, sizeof buf, "%.2f,%.0f,%.6g,%.6g,%.6g,%.6g,%.0f,%.6g,%.6g,%.6g,%.0f,%.6g,%.6g\n", energy_.whole.center_deg(i), count_.sums()[k],
                  energy_.whole.sums()[k], ed[k] * norm, impulse_.sums()[k], ld[k] * norm, count_rot_.sums()[k], energy_rot_.sums()[k], er[k] * norm,
                  impulse_rot_.sums()[k], charge_count_.sums()[k], charge_energy_.whole.sums()[k], cd[k] * norm);
    csv << buf;
  }
  csv.commit();
  if (!gnuplot_available() || !(energy_.whole.total() > 0 || charge_energy_.whole.total() > 0)) return;
  std::ostringstream gp;
  gp << gnuplot_png_terminal() << "set output outfile\nset termoption noenhanced\nset datafile separator ','\nset grid\nset key box opaque top left\n"
     << "set title 'Shell impact map, " << scene_->name << " (θ from the bottom, in the rotation direction)'\n"
     << "set xlabel 'shell angle θ (°)'\nset ylabel 'impact energy density (W per deg per m)'\nset xrange [0:360]\nset xtics 30\n";
  if (d.peak.found) gp << "set arrow from " << d.peak.theta_deg << ", graph 0 to " << d.peak.theta_deg << ", graph 1 nohead dt 2 lc rgb '#1f77b4'\n";
  if (c.peak.found) gp << "set arrow from " << c.peak.theta_deg << ", graph 0 to " << c.peak.theta_deg << ", graph 1 nohead dt 2 lc rgb '#d62728'\n";
  gp << "plot 'shell_impacts.csv' skip 1 using 1:4 with lines lw 2 lc rgb '#1f77b4' title 'direct shell impacts (fixed frame)', "
     << "'' skip 1 using 1:13 with lines lw 2 lc rgb '#d62728' title 'charge impacts at B (paper construction)', "
     << "'' skip 1 using 1:9 with lines lc rgb '#7f7f7f' title 'direct, rotating frame'";
  // The dashed peak lines in the key (keyentry: a key line without data).
  if (d.peak.found) gp << ", keyentry with lines dt 2 lc rgb '#1f77b4' title 'peak of the direct impacts, " << theta_text(d.peak.theta_deg) << "°'";
  if (c.peak.found) gp << ", keyentry with lines dt 2 lc rgb '#d62728' title 'peak of the charge impacts, " << theta_text(c.peak.theta_deg) << "°'";
  gp << "\n";
  run_gnuplot(dir_, "shell_impacts.png", gp.str());
}

void ShellImpactMap::save(StateWriter& w) const {
  w.put("impacts.own_flights", bool(own_flights_));
  if (own_flights_) own_flights_->save(w);
  w.put("impacts.flights_seen", std::uint64_t(flights_seen_));
  w.put("impacts.prev_v_m_s", prev_v_);
  w.put("impacts.prev_touch", prev_touch_);
  w.put("impacts.have_prev", have_prev_);
  // The records in the order of the checkpoints written before the maps were BlockedHistograms (so those resume):
  // the ten histograms, the two maps' closed blocks, then the times.
  for (const AngularHistogram* h : {&count_, &energy_.whole, &impulse_, &count_rot_, &energy_rot_, &impulse_rot_, &charge_count_, &charge_energy_.whole,
                                    &energy_.current, &charge_energy_.current})
    h->save(w);
  for (const auto* blocks : {&energy_.closed, &charge_energy_.closed}) save_histograms(w, "impacts.blocks", *blocks);
  for (double v : {clock_.start_s, window_s_, last_t_}) w.put("impacts.time_s", v);
  w.put("impacts.impacts", impacts_);
  w.put("impacts.charge_impacts", charge_impacts_);
}

void ShellImpactMap::resume(const RunContext& ctx, const Frame& f, StateReader& r) {
  begin(ctx, f);
  if (r.value<bool>("impacts.own_flights") != bool(own_flights_)) r.fail("impacts.own_flights", "written by a run that fed its flight tracker otherwise");
  if (own_flights_) own_flights_->restore(r);
  flights_seen_ = size_t(r.value<std::uint64_t>("impacts.flights_seen"));
  r.get("impacts.prev_v_m_s", prev_v_, (long long)f.size());
  r.get("impacts.prev_touch", prev_touch_, (long long)f.size());
  r.get("impacts.have_prev", have_prev_);
  for (AngularHistogram* h : {&count_, &energy_.whole, &impulse_, &count_rot_, &energy_rot_, &impulse_rot_, &charge_count_, &charge_energy_.whole,
                              &energy_.current, &charge_energy_.current})
    h->restore(r);
  for (auto* blocks : {&energy_.closed, &charge_energy_.closed}) restore_histograms(r, "impacts.blocks", s_.bin_deg, *blocks);
  for (double* v : {&clock_.start_s, &window_s_, &last_t_}) r.get("impacts.time_s", *v);
  r.get("impacts.impacts", impacts_);
  r.get("impacts.charge_impacts", charge_impacts_);
}

}  // namespace millsim
