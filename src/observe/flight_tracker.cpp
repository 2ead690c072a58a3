#include "observe/flight_tracker.h"

#include <algorithm>
#include <cmath>

#include "scene/shell_angle.h"

namespace millsim {

FlightTracker::FlightTracker(const FlightTrackerSettings& s) : s_(s) {
  min_flight_ = s.min_flight_s > 0 ? s.min_flight_s : 0.2 * std::sqrt(s.shell_radius_m / std::max(s.gravity_m_s2, 1e-9));
}

void FlightTracker::observe(const Frame& f) {
  const auto& P = *f.props;
  const int n = P.balls;  // balls come first; coal is not tracked
  if (int(state_.size()) < n) state_.resize(n);
  wall_touch_.assign(n, 0);
  for (const auto& w : f.wall_contacts)
    if (w.wall == WallKind::Shell && w.particle < n) wall_touch_[w.particle] = 1;
  const double R = s_.shell_radius_m;

  for (int i = 0; i < n; ++i) {
    BallState& b = state_[i];
    const Eigen::Vector3d& x = f.position_m[i];
    const Eigen::Vector3d& v = f.velocity_m_s[i];
    // Touching a ball or the drum: coal (~1/100 of a ball's mass) does not end or prevent a flight.
    const bool touching = (f.ball_wall_contacts.empty() ? f.contacts[i] : f.ball_wall_contacts[i]) > 0;
    if (b.flying) {
      b.f.apex_z_m = std::max(b.f.apex_z_m, x.z());
      // The paper's D: the peak of |v_z| at the end of the flight, i.e. while falling (the first-contact
      // frame included). A ball that meets something on its way up never falls: not a flight to D.
      if (v.z() < 0 && std::abs(v.z()) >= b.peak_vz) {
        b.peak_vz = std::abs(v.z());
        b.f.t_D_s = f.time_s;
        b.f.D_m = x;
        b.f.vD_m_s = v;
      }
      if (!touching) continue;
      b.flying = false;
      Flight& fl = b.f;
      fl.first_contact_m = x;
      fl.first_contact_wall = wall_touch_[i] != 0;
      fl.flight_time_s = fl.t_D_s - fl.t_detach_s;
      if (b.peak_vz >= 0 && f.time_s - fl.t_detach_s >= min_flight_) {
        const Eigen::Vector2d d(fl.D_m.y(), fl.D_m.z());
        fl.B_m = d.norm() > 0 ? Eigen::Vector2d(R * d / d.norm()) : Eigen::Vector2d(0, -R);
        fl.theta_B_deg = shell_theta_deg(fl.B_m.x(), fl.B_m.y());
        fl.drop_height_m = fl.apex_z_m - fl.D_m.z();
        fl.impact_speed_m_s = fl.vD_m_s.norm();
        fl.impact_energy_J = 0.5 * fl.mass_kg * fl.vD_m_s.squaredNorm();
        fl.lands_below_axis = fl.D_m.z() < 0;
        flights_.push_back(fl);
      }
      // fall through: the ball touches something again; decide whether it rides the shell
    }
    if (touching) {
      // Near the shell: touching it, or the surface within one diameter of it (|x| + r >= R - 2 r).
      // The angle is computed only for those (this runs for every ball at every step).
      const double r = P.radius_m[i];
      const double rho_min = std::max(0.0, R - 3 * r);
      const bool near_shell = wall_touch_[i] || x.y() * x.y() + x.z() * x.z() >= rho_min * rho_min;
      b.riding = near_shell && shell_lifting_half(x.y(), x.z());
      continue;
    }
    if (b.riding) {
      // Detachment: an outermost-layer ball touches nothing (its v_y is constant from here on).
      b.riding = false;
      b.flying = true;
      b.peak_vz = v.z() < 0 ? std::abs(v.z()) : -1.0;  // -1: not falling yet
      Flight& fl = b.f;
      fl = Flight{};
      fl.particle = i;
      fl.radius_m = P.radius_m[i];
      fl.mass_kg = P.mass_kg[i];
      fl.t_detach_s = f.time_s;
      fl.detach_m = x;
      fl.detach_v_m_s = v;
      fl.detach_theta_deg = shell_theta_deg(x.y(), x.z());
      fl.apex_z_m = x.z();
      fl.t_D_s = f.time_s;
      fl.D_m = x;
      fl.vD_m_s = v;
    }
  }
}

void FlightTracker::save(StateWriter& w) const {
  w.put("flight_tracker.state", state_);
  w.put("flight_tracker.flights", flights_);
}

void FlightTracker::restore(StateReader& r) {
  r.get("flight_tracker.state", state_);
  r.get("flight_tracker.flights", flights_);
}

}  // namespace millsim
