#include "observe/flight_tracker.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "scene/shell_angle.h"

namespace millsim {

FlightTracker::FlightTracker(const FlightTrackerSettings& s) : s_(s) {
  min_flight_ = s.min_flight_s > 0 ? s.min_flight_s : 0.2 * std::sqrt(s.shell_radius_m / std::max(s.gravity_m_s2, 1e-9));
}

bool ball_outboard(const Eigen::Vector3d& xi, double ri, const Eigen::Vector3d& xj, double rj) {
  const double rho_i = std::hypot(xi.y(), xi.z());
  if (!(rho_i > 0)) return false;
  const double uy = xi.y() / rho_i, uz = xi.z() / rho_i;
  const double along = xj.y() * uy + xj.z() * uz;  // j's distance from the axis along i's ray
  if (!(along > rho_i + ri)) return false;
  const double across = xj.y() * uz - xj.z() * uy, dx = xj.x() - xi.x();
  return across * across + dx * dx < (ri + rj) * (ri + rj);
}

void FlightTracker::index_balls(const Frame& f) {
  const int n = f.props->balls;
  if (max_radius_m_ <= 0)
    for (int i = 0; i < n; ++i) max_radius_m_ = std::max(max_radius_m_, f.props->radius_m[i]);
  // Cells 2 r_max long axially and 4 r_max / R wide in angle (twice a ball's width at the shell), over the
  // whole circle so that a ball near the top or the bottom sees its neighbours across 0 and 180 deg.
  double x_lo = 1e300, x_hi = -1e300;
  for (int i = 0; i < n; ++i) {
    x_lo = std::min(x_lo, f.position_m[i].x());
    x_hi = std::max(x_hi, f.position_m[i].x());
  }
  cell_x_m_ = 2 * max_radius_m_;
  x0_m_ = x_lo;
  n_x_ = std::max(1, int(std::min((x_hi - x_lo) / cell_x_m_, 1e6)) + 1);
  n_angle_ = std::max(3, int(std::ceil(2 * std::numbers::pi / (4 * max_radius_m_ / s_.shell_radius_m))));
  cell_angle_rad_ = 2 * std::numbers::pi / n_angle_;
  std::vector<int> cell(static_cast<size_t>(n));
  cell_start_.assign(size_t(n_angle_) * size_t(n_x_) + 1, 0);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& x = f.position_m[i];
    double a = std::atan2(-x.y(), -x.z());  // the shell angle (scene/shell_angle.h), in radians
    if (a < 0) a += 2 * std::numbers::pi;
    const int ca = std::min(n_angle_ - 1, std::max(0, int(a / cell_angle_rad_)));
    const int cx = std::min(n_x_ - 1, std::max(0, int((x.x() - x0_m_) / cell_x_m_)));
    cell[size_t(i)] = ca * n_x_ + cx;
    ++cell_start_[size_t(cell[size_t(i)]) + 1];
  }
  for (size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_items_.resize(size_t(n));
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < n; ++i) cell_items_[size_t(fill[size_t(cell[size_t(i)])]++)] = i;
  indexed_time_s_ = f.time_s;
}

bool FlightTracker::ball_covered(const Frame& f, int i) {
  // The cells are of the frame last indexed (at most kIndexRefresh_s old); the positions tested are this frame's.
  if (!(f.time_s < indexed_time_s_ + kIndexRefresh_s - 1e-12) || f.time_s < indexed_time_s_) index_balls(f);
  const Eigen::Vector3d& xi = f.position_m[i];
  const double ri = f.props->radius_m[i], reach_m = ri + max_radius_m_ + kIndexSlack_m;
  const double rho = std::hypot(xi.y(), xi.z());
  // An outboard ball's centre lies within reach_m of i's ray and further out than i: within asin(reach / rho)
  // of i's angle, and within reach_m axially.
  const double reach_rad = reach_m >= rho ? std::numbers::pi : std::asin(reach_m / rho);
  const int span = std::min(n_angle_ / 2, int(std::ceil(reach_rad / cell_angle_rad_)));
  double ai = std::atan2(-xi.y(), -xi.z());
  if (ai < 0) ai += 2 * std::numbers::pi;
  const int ca = std::min(n_angle_ - 1, int(ai / cell_angle_rad_));
  const int cx0 = std::max(0, int((xi.x() - reach_m - x0_m_) / cell_x_m_)), cx1 = std::min(n_x_ - 1, int((xi.x() + reach_m - x0_m_) / cell_x_m_));
  for (int da = -span; da <= span; ++da) {
    const int a = ((ca + da) % n_angle_ + n_angle_) % n_angle_;
    for (int cx = cx0; cx <= cx1; ++cx) {
      const int c = a * n_x_ + cx;
      for (int k = cell_start_[size_t(c)]; k < cell_start_[size_t(c) + 1]; ++k) {
        const int j = cell_items_[size_t(k)];
        if (j != i && ball_outboard(xi, ri, f.position_m[j], f.props->radius_m[j])) return true;
      }
    }
  }
  return false;
}

bool FlightTracker::flight_ends(BallState& b, const Frame& f, int i, bool touch_all, bool ends) const {
  const Eigen::Vector3d& x = f.position_m[i];
  const Eigen::Vector3d& v = f.velocity_m_s[i];
  b.f.apex_z_m = std::max(b.f.apex_z_m, x.z());
  // The paper's D: the peak of |v_z| at the end of the flight, i.e. while falling (the first-contact
  // frame included). A ball that meets something on its way up never falls: not a flight to D.
  if (v.z() < 0 && std::abs(v.z()) >= b.peak_vz) {
    b.peak_vz = std::abs(v.z());
    b.f.t_D_s = f.time_s;
    b.f.D_m = x;
    b.f.vD_m_s = v;
  }
  // Coal that does not end a flight still ends it once the ball has fallen and no longer falls: it came to
  // rest in a coal bed without meeting a ball.
  return ends || (touch_all && b.peak_vz >= 0 && v.z() >= 0);
}

void FlightTracker::land(BallState& b, const Frame& f, int i) {
  const double R = s_.shell_radius_m;
  b.flying = false;
  Flight& fl = b.f;
  fl.first_contact_m = f.position_m[i];
  fl.first_contact_wall = wall_touch_[i] != 0;
  fl.flight_time_s = fl.t_D_s - fl.t_detach_s;
  if (b.peak_vz < 0 || f.time_s - fl.t_detach_s < min_flight_) return;
  const Eigen::Vector2d d(fl.D_m.y(), fl.D_m.z());
  fl.B_m = d.norm() > 0 ? Eigen::Vector2d(R * d / d.norm()) : Eigen::Vector2d(0, -R);
  fl.theta_B_deg = shell_theta_deg(fl.B_m.x(), fl.B_m.y());
  fl.drop_height_m = fl.apex_z_m - fl.D_m.z();
  fl.impact_speed_m_s = fl.vD_m_s.norm();
  fl.impact_energy_J = 0.5 * fl.mass_kg * fl.vD_m_s.squaredNorm();
  fl.lands_below_axis = fl.D_m.z() < 0;
  flights_.push_back(fl);
}

bool FlightTracker::rides(const Frame& f, int i) const {
  const Eigen::Vector3d& x = f.position_m[i];
  // The outer-ball layer: whether a ball lies outboard is asked at detachment only.
  if (s_.layer == TrackerLayer::OuterBall) return shell_lifting_half(x.y(), x.z());
  // Near the shell: touching it, or the surface within one diameter of it (|x| + r >= R - 2 r).
  // The angle is computed only for those (this runs for every ball at every step).
  const double R = s_.shell_radius_m;
  const double rho_min = std::max(0.0, R - 3 * f.props->radius_m[i]);
  const bool near_shell = wall_touch_[i] || x.y() * x.y() + x.z() * x.z() >= rho_min * rho_min;
  return near_shell && shell_lifting_half(x.y(), x.z());
}

void FlightTracker::start_flight(BallState& b, const Frame& f, int i) {
  const Eigen::Vector3d& x = f.position_m[i];
  const Eigen::Vector3d& v = f.velocity_m_s[i];
  b.flying = true;
  b.peak_vz = v.z() < 0 ? std::abs(v.z()) : -1.0;  // -1: not falling yet
  Flight& fl = b.f;
  fl = Flight{};
  fl.particle = i;
  fl.radius_m = f.props->radius_m[i];
  fl.mass_kg = f.props->mass_kg[i];
  fl.t_detach_s = f.time_s;
  fl.detach_m = x;
  fl.detach_v_m_s = v;
  fl.detach_theta_deg = shell_theta_deg(x.y(), x.z());
  fl.apex_z_m = x.z();
  fl.t_D_s = f.time_s;
  fl.D_m = x;
  fl.vD_m_s = v;
}

void FlightTracker::observe(const Frame& f) {
  const int n = f.props->balls;  // balls come first; coal is not tracked
  if (int(state_.size()) < n) state_.resize(n);
  wall_touch_.assign(n, 0);
  for (const auto& w : f.wall_contacts)
    if (w.wall == WallKind::Shell && w.particle < n) wall_touch_[w.particle] = 1;

  for (int i = 0; i < n; ++i) {
    BallState& b = state_[i];
    // Touching anything, or only a ball or the drum (coal left out: ~1/100 of a ball's mass). `held`: a riding
    // ball has not detached; `ends`: a flight ends.
    const bool touch_all = f.contacts[i] > 0;
    const bool touch_bw = f.ball_wall_contacts.empty() ? touch_all : f.ball_wall_contacts[i] > 0;
    const bool held = s_.coal_holds ? touch_all : touch_bw, ends = s_.coal_ends_flight ? touch_all : touch_bw;
    if (b.flying) {
      if (!flight_ends(b, f, i, touch_all, ends)) continue;
      land(b, f, i);  // then on: the ball touches something again; does it ride the shell?
    }
    if (held) {
      b.riding = rides(f, i);
    } else if (b.riding) {
      // Detachment: an outermost-layer ball touches nothing (its v_y is constant from here on).
      b.riding = false;
      if (s_.layer != TrackerLayer::OuterBall || !ball_covered(f, i)) start_flight(b, f, i);
    }
  }
}

void FlightTracker::save(StateWriter& w, const std::string& prefix) const {
  w.put((prefix + ".state").c_str(), state_);
  w.put((prefix + ".flights").c_str(), flights_);
}

void FlightTracker::restore(StateReader& r, const std::string& prefix) {
  r.get((prefix + ".state").c_str(), state_);
  r.get((prefix + ".flights").c_str(), flights_);
  indexed_time_s_ = -1e300;
}

}  // namespace millsim
