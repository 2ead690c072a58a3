// FrameTotals (engine/frame.h): the sums over a frame's particles that observers read every step, in fixed
// blocks. An engine that has the frame's particles on several threads sums its own blocks there, in its own
// order of the particles (frame.totals_valid: the DEM engine); observers of other frames sum the frame's
// blocks here, in the charge's order. The block order fixes the bits either way.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "engine/frame.h"

namespace millsim {

/// Particles per block (charge order).
inline constexpr std::size_t kFrameTotalsBlock = 256;

/// Adds one particle to t (t.gravity_m_s2 set): charge index, mass (kg), moment of inertia (kg m^2), centre
/// (m), velocity (m/s), spin (rad/s); whether it is a ball, its count of touching balls and walls (a ball
/// with 0 flies; < 0: not known, not counted) and of all its contacts. Every sum below goes through it, so
/// an engine that sums its particles in its own order performs the same operations per particle.
/// (Inline, below: called out of line, each particle's sums went through memory, a chain of stores and
/// loads from one particle to the next that slowed the engine's totals; docs/benchmark.md,
/// "The DEM: contact kernel and branches".)
inline void add_particle(FrameTotals& t, std::int32_t index, double m, double inertia, const Eigen::Vector3d& r, const Eigen::Vector3d& v,
                         const Eigen::Vector3d& w, bool ball, int touch, int contacts);
/// The totals of particles [begin, end) of f, with gravity g (m/s^2).
FrameTotals block_totals(const Frame& f, std::size_t begin, std::size_t end, double gravity_m_s2);
/// Adds the totals of the next block (in charge order) to `total`.
void add_block(FrameTotals& total, const FrameTotals& block);
/// The totals of the whole frame: its blocks in order (f.totals where the engine summed them for g).
FrameTotals frame_totals(const Frame& f, double gravity_m_s2);

/// |a|^2 summed as a_x^2 + (a_y^2 + a_z^2) in every translation unit: Eigen's squaredNorm() sums in another
/// order where it vectorises (frame_totals.cpp) than where it does not (the DEM engine), and an engine's
/// extremes (the fastest ball) then differed in the last bit from the frame's.
inline double squared_norm3(const Eigen::Vector3d& a) { return a.x() * a.x() + (a.y() * a.y() + a.z() * a.z()); }

inline void add_particle(FrameTotals& t, std::int32_t index, double m, double inertia, const Eigen::Vector3d& r, const Eigen::Vector3d& v,
                         const Eigen::Vector3d& w, bool ball, int touch, int contacts) {
  const double g = t.gravity_m_s2;
  // A ball: its speed, and whether it flies (touching nothing; see Frame::ball_wall_contacts).
  if (ball) {
    t.ball_speed_sum_m_s += std::sqrt(squared_norm3(v));
    if (touch == 0) {
      ++t.airborne_balls;
      if (r.z() > 0) {
        ++t.airborne_above_axis;
        t.highest_airborne_z_m = std::max(t.highest_airborne_z_m, r.z());
      }
    }
  }
  t.contact_sum += contacts;
  const double v2 = squared_norm3(v);
  t.mass_kg += m;
  t.kinetic_J += 0.5 * m * v2 + 0.5 * inertia * squared_norm3(w);
  t.potential_J += m * g * r.z();
  t.angular_momentum_x += m * (r.y() * v.z() - r.z() * v.y()) + inertia * w.x();
  t.gravity_torque_x += -g * m * r.y();
  t.mass_moment += m * r;
  if (!r.allFinite() || !v.allFinite() || !w.allFinite()) {
    t.finite = false;
    return;
  }
  t.translational_kinetic_J += 0.5 * m * v2;
  if (v2 > t.max_speed2) t.max_speed2 = v2, t.fastest = index;
  if (ball && v2 > t.max_ball_speed2) t.max_ball_speed2 = v2, t.fastest_ball = index;
  t.max_radial2 = std::max(t.max_radial2, r.y() * r.y() + r.z() * r.z());
  t.max_abs_x = std::max(t.max_abs_x, std::abs(r.x()));
}

}  // namespace millsim
