#include "observe/collision_spectrum.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "observe/charge_state.h"
#include "util/error.h"
#include "util/output.h"
#include "util/plot.h"

namespace millsim {
namespace {

PairType type_at(int t) { return static_cast<PairType>(t); }

/// Kinetic plus potential energy of the charge in a frame. J
double mechanical_energy_J(const Frame& f, double g) {
  const ChargeSums s = charge_sums(f, g);
  return s.kinetic_J + s.potential_J;
}

}  // namespace

double CollisionSpectrum::bin_edge_J(int b) { return kMinEnergy * std::pow(10.0, double(b) / kBinsPerDecade); }

int CollisionSpectrum::bin_of(double e) {
  if (!(e >= kMinEnergy)) return -1;
  if (!(e < kMaxEnergy)) return kBins;
  int b = int(std::floor(std::log10(e / kMinEnergy) * kBinsPerDecade));
  // The logarithm may round across an edge: the edges as printed decide.
  if (b > 0 && e < bin_edge_J(b)) --b;
  if (b < kBins - 1 && e >= bin_edge_J(b + 1)) ++b;
  return std::min(std::max(b, 0), kBins - 1);
}

void CollisionSpectrum::Histogram::add(double e) {
  const int b = bin_of(e);
  if (b < 0) {
    ++below, below_J += e;
  } else if (b >= kBins) {
    ++above, above_J += e;
  } else {
    ++count[size_t(b)];
    energy_J[size_t(b)] += e;
  }
}

void CollisionSpectrum::begin(const RunContext& ctx, const Frame& initial) {
  if (!initial.collisions.recorded)
    throw InputError(ctx.scene.where("outputs.collision_spectrum") + ": outputs.collision_spectrum: engine " + ctx.engine.name +
                     " records no contacts (a LIGGGHTS replay has the dumps' positions only); allowed: false with this engine, true with "
                     "engine.kind = dem or bullet");
  scene_ = &ctx.scene;
  dir_ = ctx.out_dir;
  min_speed_ = ctx.scene.outputs.collision_min_speed_m_s;
  split_ = initial.collisions.dissipation_split;
  charge_mass_kg_ = 0;
  for (double m : initial.props->mass_kg) charge_mass_kg_ += m;
  energy_last_J_ = mechanical_energy_J(initial, scene_->run.gravity_m_s2);
}

void CollisionSpectrum::observe(const Frame& f) {
  // The step belongs to the window when it starts at or after startup_s (as in the PowerMeter).
  const bool window = in_statistics_window(*scene_, f.time_s - f.dt_s + 1e-12);
  if (window && !window_open_) {
    window_open_ = true;
    energy_open_J_ = energy_last_J_;
  }
  energy_last_J_ = mechanical_energy_J(f, scene_->run.gravity_m_s2);
  if (!window) return;
  window_s_ += f.dt_s;
  drive_J_ += f.drum_torque_Nm * f.drum_speed_rad_s * f.dt_s;
  for (int t = 0; t < kPairTypeCount; ++t) dissipated_[size_t(t)] += f.collisions.dissipated_J[size_t(t)];
  for (const Impact& im : f.collisions.impacts) {
    if (!(im.normal_speed_m_s >= min_speed_)) continue;
    const size_t t = size_t(im.type);
    normal_[t].add(0.5 * im.reduced_mass_kg * im.normal_speed_m_s * im.normal_speed_m_s);
    tangential_[t].add(0.5 * im.reduced_mass_kg * im.tangential_speed_m_s * im.tangential_speed_m_s);
  }
}

std::int64_t CollisionSpectrum::impacts() const {
  std::int64_t n = 0;
  for (const Histogram& h : normal_) {
    n += h.below + h.above;
    for (std::int64_t c : h.count) n += c;
  }
  return n;
}

double CollisionSpectrum::dissipation_W() const {
  if (!(window_s_ > 0)) return 0.0;
  if (!split_) return drive_power_W() - energy_change_W();
  double d = 0;
  for (double x : dissipated_) d += x;
  return d / window_s_;
}

void CollisionSpectrum::finish(Measurements& j, bool) {
  const double T = window_s_;
  const double per_s = T > 0 ? 1.0 / T : 0.0;
  std::map<std::string, std::int64_t> by_pair;
  std::int64_t out_of_range = 0;
  double impact_J = 0;
  for (int t = 0; t < kPairTypeCount; ++t) {
    const Histogram& h = normal_[size_t(t)];
    std::int64_t n = h.below + h.above;
    for (std::int64_t c : h.count) n += c;
    by_pair[pair_type_name(type_at(t))] = n;
    out_of_range += h.below + h.above;
    impact_J += h.below_J + h.above_J;
    for (double e : h.energy_J) impact_J += e;
  }
  j.put_count("collision_impacts", impacts());
  j.put_counts("collision_impacts_by_pair", by_pair);
  j.put_count("collision_impacts_out_of_range", out_of_range);
  j.put_number("collision_impact_rate_per_s", double(impacts()) * per_s);
  j.put_number("collision_impact_power_W", impact_J * per_s);
  j.put_number("collision_min_speed_m_s", min_speed_);
  const double drive = drive_power_W(), diss = dissipation_W();
  j.put_number("dissipation_W", diss);
  j.put_text("dissipation_source", split_ ? "contacts" : "balance");
  j.put_number("dissipation_drive_power_W", drive);
  j.put_number("dissipation_energy_change_W", energy_change_W());
  if (split_) {
    for (int t = 0; t < kPairTypeCount; ++t)
      j.put_number(std::string("dissipation_") + pair_type_name(type_at(t)) + "_W", dissipated_[size_t(t)] * per_s);
    j.put_number("dissipation_balance_rel_error", drive != 0 ? (diss - drive) / std::abs(drive) : NAN);
  }
  if (dir_.empty()) return;

  const double per_kg = charge_mass_kg_ > 0 ? per_s / charge_mass_kg_ : 0.0;
  AtomicFile csv(join_path(dir_, "collision_spectrum.csv"));
  csv << "# impacts: contact onsets approaching at >= " << min_speed_ << " m/s in the statistics window of " << T
      << " s; normal_*: binned by 1/2 m* v_n^2, tangential_*: by 1/2 m* v_t^2 (m* reduced mass, a wall's partner the particle's mass); "
      << kBinsPerDecade << " bins per decade; *_per_kg: per kg of the charge in the slice (" << charge_mass_kg_ << " kg)\n";
  csv << "# dissipation_W (" << (split_ ? "contacts" : "balance: drive power - d(KE + PE)/dt") << "): " << diss << "; drive power " << drive
      << " W; d(KE + PE)/dt " << energy_change_W() << " W";
  if (split_)
    for (int t = 0; t < kPairTypeCount; ++t) csv << "; " << pair_type_name(type_at(t)) << " " << dissipated_[size_t(t)] * per_s << " W";
  csv << "\n";
  csv << "pair_type,E_lo_J,E_hi_J,normal_impacts,normal_rate_per_s,normal_rate_per_s_per_kg,normal_energy_rate_W,tangential_impacts,"
         "tangential_rate_per_s,tangential_rate_per_s_per_kg,tangential_energy_rate_W\n";
  std::string plotted;
  for (int t = 0; t < kPairTypeCount; ++t) {
    const Histogram &hn = normal_[size_t(t)], &ht = tangential_[size_t(t)];
    bool any = false;
    for (int b = 0; b < kBins; ++b) {
      const size_t k = size_t(b);
      any = any || hn.count[k] > 0;
      char buf[512];
      std::snprintf(buf, sizeof buf, "%s,%.6g,%.6g,%lld,%.6g,%.6g,%.6g,%lld,%.6g,%.6g,%.6g\n", pair_type_name(type_at(t)), bin_edge_J(b),
                    bin_edge_J(b + 1), (long long)hn.count[k], double(hn.count[k]) * per_s, double(hn.count[k]) * per_kg, hn.energy_J[k] * per_s,
                    (long long)ht.count[k], double(ht.count[k]) * per_s, double(ht.count[k]) * per_kg, ht.energy_J[k] * per_s);
      csv << buf;
    }
    if (any) plotted += std::string(plotted.empty() ? "" : " ") + pair_type_name(type_at(t));
  }
  csv.commit();
  if (!gnuplot_available() || plotted.empty()) return;
  std::ostringstream gp;
  gp << gnuplot_png_terminal()
     << "set output outfile\nset termoption noenhanced\nset datafile separator ','\nset grid\nset key box opaque top right\n"
     << "set logscale xy\nset format x '1e%L'\nset format y '1e%L'\n"
     << "set title 'Collision spectrum, " << scene_->name << " (impacts >= " << min_speed_ << " m/s, " << T << " s window)'\n"
     << "set xlabel 'normal impact energy 1/2 m* v_n^2 (J)'\nset ylabel 'impacts per s per bin (" << kBinsPerDecade << " bins per decade)'\n"
     << "plot for [t in \"" << plotted << "\"] 'collision_spectrum.csv' skip 3 using (sqrt($2*$3)):(strcol(1) eq t && $5 > 0 ? $5 : 1/0) "
     << "with linespoints lw 2 pt 7 ps 0.6 title t\n";
  run_gnuplot(dir_, "collision_spectrum.png", gp.str());
}

void CollisionSpectrum::save(StateWriter& w) const {
  for (const auto* hs : {&normal_, &tangential_})
    for (const Histogram& h : *hs) {
      w.put("spectrum.count", h.count);
      w.put("spectrum.energy_J", h.energy_J);
      w.put("spectrum.outside", std::array<std::int64_t, 2>{h.below, h.above});
      w.put("spectrum.outside_J", std::array<double, 2>{h.below_J, h.above_J});
    }
  w.put("spectrum.dissipated_J", dissipated_);
  w.put("spectrum.window_open", window_open_);
  for (double v : {window_s_, drive_J_, energy_last_J_, energy_open_J_}) w.put("spectrum.sum", v);
}

void CollisionSpectrum::resume(const RunContext& ctx, const Frame& f, StateReader& r) {
  begin(ctx, f);
  for (auto* hs : {&normal_, &tangential_})
    for (Histogram& h : *hs) {
      r.get("spectrum.count", h.count, kBins);
      r.get("spectrum.energy_J", h.energy_J, kBins);
      std::array<std::int64_t, 2> n{};
      std::array<double, 2> e{};
      r.get("spectrum.outside", n);
      r.get("spectrum.outside_J", e);
      h.below = n[0], h.above = n[1], h.below_J = e[0], h.above_J = e[1];
    }
  r.get("spectrum.dissipated_J", dissipated_);
  r.get("spectrum.window_open", window_open_);
  for (double* v : {&window_s_, &drive_J_, &energy_last_J_, &energy_open_J_}) r.get("spectrum.sum", *v);
}

}  // namespace millsim
