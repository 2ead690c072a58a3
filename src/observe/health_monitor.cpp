#include "observe/health_monitor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "engine/frame_totals.h"
#include "util/error.h"

namespace millsim {

const char* HealthMonitor::check_name(int c) {
  static const char* names[] = {"non_finite", "escaped", "overlap", "speed", "energy"};
  return names[c];
}

void HealthMonitor::begin(const RunContext& ctx, const Frame& initial) {
  scene_ = &ctx.scene;
  shell_r_ = ctx.geometry.shell_corner_radius_m();
  half_x_ = ctx.geometry.half_length_m;
  // A particle cannot move faster than the shell plus a free fall across the diameter, except by a
  // collision with a much heavier one: struck at v_h while it moves at v_l against it, it leaves at
  // (1 + e) v_h + e v_l, up to (1 + 2e) x the bound. Beyond 1.5 x the bound, or (1 + 2 e_max) x where that is
  // more, is numerical trouble for a ball (coal, which can be squeezed out faster, has its own limit below).
  // The total kinetic energy cannot exceed every particle at the bound.
  const double vb = physical_speed_bound(*scene_);
  double e_max = 0;
  for (const auto& pc : scene_->contact.pairs) e_max = std::max(e_max, pc.restitution);
  speed_factor_ = std::max(1.5, 1 + 2 * e_max);
  speed_limit_ = speed_factor_ * vb;
  // A light particle pinched between a heavy one and the bed is squeezed out faster than any collision of two
  // gives: the DEM's 10 mm coal in the paper's 10 % fill left past 1.5 x the bound as the first cataracting
  // balls landed on the toe (docs/running.md has the speeds). It cannot carry more kinetic energy
  // than the heaviest particle at the balls' limit, so the particles that are not balls (coal) are held to
  // the speed at which the lightest of them would: speed_limit sqrt(m_heaviest / m_lightest).
  const auto& P = *initial.props;
  double m = 0, m_heaviest = 0, m_light = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < P.size(); ++i) {
    m += P.mass_kg[i];
    m_heaviest = std::max(m_heaviest, P.mass_kg[i]);
    if (P.species[i] != Species::Ball) m_light = std::min(m_light, P.mass_kg[i]);
  }
  light_speed_limit_ = std::isfinite(m_light) ? speed_limit_ * std::max(1.0, std::sqrt(m_heaviest / m_light)) : speed_limit_;
  energy_limit_ = 0.5 * m * vb * vb;
}

FrameParts HealthMonitor::reads(const Frame& f) const {
  // observe()'s tests on the totals, as it makes them: any that fails reads particles.
  const FrameTotals t = frame_totals(f, scene_->run.gravity_m_s2);
  const bool fails = !inside(t) || too_fast(std::sqrt(t.max_ball_speed2)) || too_fast_light(std::sqrt(t.max_speed2)) || too_energetic(t.translational_kinetic_J) ||
         too_deep(f);
  return fails ? FrameParts::all : FrameParts::totals;
}

void HealthMonitor::fail(int check, const Frame& f, int particle, const std::string& what) {
  ++counts_[check];
  if (!first_.empty()) return;
  if (particle >= 0 && !particle_current(f, particle))
    throw std::logic_error("health monitor: a failed check names a particle of a stale frame");
  std::ostringstream o;
  o << "step " << f.step << " (t = " << f.time_s << " s): check '" << check_name(check) << "'";
  if (particle >= 0) {
    const auto& P = *f.props;
    o << ": particle " << particle << " (" << (P.species[particle] == Species::Ball ? "ball" : "coal") << ", r = " << P.radius_m[particle]
      << " m, at (" << f.position_m[particle].x() << ", " << f.position_m[particle].y() << ", " << f.position_m[particle].z() << ") m)";
  }
  o << " " << what;
  first_ = o.str();
  if (scene_->run.on_health == HealthAction::Stop)
    throw RunError(first_ + ". The run stops here (run.on_health = \"warn\" counts and goes on); a smaller engine.dt_s usually helps.");
}

void HealthMonitor::observe(const Frame& f) {
  // The frame's totals (the engine's, where it summed them on its threads) answer the speed and energy
  // checks: their kinetic energy and fastest particles are those of the finite particles, escaped or not.
  // Only when a particle is non-finite or outside the drum are the particles visited, to name it.
  const FrameTotals t = frame_totals(f, scene_->run.gravity_m_s2);
  const double kinetic = t.translational_kinetic_J;
  const int worst_speed = t.fastest, worst_ball = t.fastest_ball;
  const double worst_v = std::sqrt(t.max_speed2), worst_ball_v = std::sqrt(t.max_ball_speed2);
  bool reported[kChecks] = {};
  const bool all_inside = inside(t);
  if (!all_inside && f.current != FrameParts::all) throw std::logic_error("health monitor: the totals call for the particles of a stale frame");
  for (size_t i = 0; !all_inside && i < f.size(); ++i) {
    const Eigen::Vector3d& x = f.position_m[i];
    const Eigen::Vector3d& v = f.velocity_m_s[i];
    if (!x.allFinite() || !v.allFinite() || !f.omega_rad_s[i].allFinite()) {
      if (!reported[NonFinite]) fail(NonFinite, f, int(i), "has a non-finite position or velocity");
      reported[NonFinite] = true;
      continue;
    }
    const double r2_yz = x.y() * x.y() + x.z() * x.z();  // squared: no root on the every-step path
    if (r2_yz > shell_r_ * shell_r_ || std::abs(x.x()) > half_x_) {
      const double r_yz = std::sqrt(r2_yz);
      const bool is_new = escaped_.insert(int(i)).second;
      if (!reported[Escaped] && is_new) {
        std::ostringstream o;
        o << "is outside the drum (" << (r_yz > shell_r_ ? "past the shell" : "past an end wall") << ")";
        fail(Escaped, f, int(i), o.str());
        reported[Escaped] = true;
      }
    }
  }
  if (too_fast(worst_ball_v)) {
    std::ostringstream o;
    o << "moves at " << worst_ball_v << " m/s, above " << speed_factor_ << " x the physical bound sqrt((omega R)^2 + 4 g R) = " << speed_limit_
      << " m/s";
    fail(Speed, f, worst_ball, o.str());
  } else if (too_fast_light(worst_v)) {
    std::ostringstream o;
    o << "moves at " << worst_v << " m/s, above " << light_speed_limit_ << " m/s: " << speed_factor_
      << " x the physical bound sqrt((omega R)^2 + 4 g R), times sqrt(m_heaviest / m_lightest coal) (the heaviest particle's kinetic energy)";
    fail(Speed, f, worst_speed, o.str());
  }
  if (too_energetic(kinetic)) {
    std::ostringstream o;
    o << "total kinetic energy " << kinetic << " J exceeds the physical bound " << energy_limit_ << " J (energy blow-up)";
    fail(Energy, f, -1, o.str());
  }
  max_overlap_rel_ = std::max(max_overlap_rel_, f.max_overlap_rel);
  if (too_deep(f)) {
    std::ostringstream o;
    o << "overlaps a neighbour or wall by " << 100 * f.max_overlap_rel << " % of the smaller radius (limit " << 100 * scene_->run.max_overlap_rel
      << " %, run.max_overlap_rel)";
    fail(Overlap, f, f.max_overlap_particle, o.str());
  }
}

void HealthMonitor::finish(Measurements& j, bool) {
  std::map<std::string, std::int64_t> h;
  for (int c = 0; c < kChecks; ++c) h[check_name(c)] = std::int64_t(counts_[c]);
  j.put_counts("health", h);
  j.put_count("escaped", std::int64_t(escaped_.size()));
  j.put_number("max_overlap_rel", max_overlap_rel_);
  if (!first_.empty()) j.put_text("health_first_failure", first_);
}

void HealthMonitor::save(StateWriter& w) const {
  w.put("health.counts", counts_);
  w.put("health.escaped", std::vector<int>(escaped_.begin(), escaped_.end()));
  w.put("health.first_failure", first_);
  w.put("health.max_overlap_rel", max_overlap_rel_);
}

void HealthMonitor::resume(const RunContext& ctx, const Frame& f, StateReader& r) {
  begin(ctx, f);
  r.get("health.counts", counts_);
  std::vector<int> esc;
  r.get("health.escaped", esc);
  escaped_ = std::set<int>(esc.begin(), esc.end());
  r.get("health.first_failure", first_);
  r.get("health.max_overlap_rel", max_overlap_rel_);
}

}  // namespace millsim
