// Frame: what an engine exposes after each step. Observers (trackers, writers, the renderer) read frames
// only and never see Bullet or the spring-dashpot engine. Mill frame and units as in scene/scene.h.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <numbers>
#include <vector>

#include "engine/overlap_histogram.h"
#include "scene/scene.h"

namespace millsim {

/// The parts of a frame, each including the ones before it: what an observer reads on a step
/// (Observer::reads) and what of the frame is of the last step (Frame::current).
enum class FrameParts : std::uint8_t {
  totals = 0,  ///< the scalars (time, drum, torque, deepest overlap), the totals, overlap histogram and collision statistics
  balls = 1,   ///< also the balls' entries of the per-particle arrays (charge indices [0, props->balls)) and the wall contacts
  all = 2,     ///< also the coal's entries: the whole frame
};

/// Per-particle properties that never change during a run (shared by all frames of a run).
struct ParticleProps {
  std::vector<double> radius_m;       ///< m
  std::vector<double> mass_kg;        ///< kg
  std::vector<double> inertia_kg_m2;  ///< moment of inertia of a solid sphere, 2/5 m r^2. kg m^2
  std::vector<Species> species;
  int balls = 0;  ///< particles [0, balls) are balls, the rest coal
  std::size_t size() const { return radius_m.size(); }
};

/// A contact between a particle and the drum (shell staves, lifters or end walls) during a step.
struct WallContact {
  std::int32_t particle = -1;                      ///< particle index
  WallKind wall = WallKind::Shell;                 ///< shell (staves and lifters) or end wall
  std::uint8_t padding_[3] = {};                   ///< zero: checkpoints copy the struct's bytes (same state, same bytes)
  Eigen::Vector3d point_m{0, 0, 0};                ///< contact point on the wall, mill frame. m
  Eigen::Vector3d normal{0, 0, 0};                 ///< unit normal from the wall towards the particle
  double normal_impulse_Ns = 0;                    ///< normal impulse on the particle over the step (>= 0). N s
  Eigen::Vector3d tangential_impulse_Ns{0, 0, 0};  ///< friction impulse on the particle over the step. N s
  double overlap_m = 0;                            ///< penetration depth (> 0 when overlapping). m
};
// The members' sizes add up to the struct's: no implicit padding, whose bytes a checkpoint would copy unset.
static_assert(sizeof(WallContact) == 4 + 1 + 3 + 3 * 24 + 2 * 8, "WallContact has implicit padding");

/// An impact: a contact that was not touching at the previous step and touches now, while its two sides
/// approach each other (docs/collision_spectrum.md).
struct Impact {
  PairType type = PairType::BallBall;  ///< pair type: two particles, or a particle and the shell (staves, lifters) or an end wall
  std::int32_t particle = -1;          ///< a particle of the contact
  std::int32_t other = -1;             ///< the other particle; -1 for a wall
  double normal_speed_m_s = 0;         ///< approach speed along the contact normal before contact (> 0). m/s
  double tangential_speed_m_s = 0;     ///< tangential speed of the contact points relative to each other before contact (>= 0). m/s
  double reduced_mass_kg = 0;          ///< m1 m2 / (m1 + m2) for two particles, the particle's mass for a wall. kg
};

/// Collision statistics of a step. Engines fill them only when the scene asks (outputs.collision_spectrum);
/// otherwise `recorded` stays false and the rest empty.
struct CollisionStats {
  bool recorded = false;           ///< the engine records impacts (and, with dissipation_split, dissipation) every step
  bool dissipation_split = false;  ///< dissipated_J is measured per contact (DEM); false: not measured (Bullet)
  std::vector<Impact> impacts;     ///< impacts of the step, in a fixed order (by particle, then its contacts)
  /// Energy the contacts removed from the charge during the step, per PairType: dashpot work, friction work
  /// and rolling-resistance work (docs/collision_spectrum.md). J
  std::array<double, kPairTypeCount> dissipated_J{};
};

/// The state after one step.
/// Totals over a frame's particles that observers read every step: the power meter's mechanical sums and
/// the health monitor's bounds. Summed in blocks of kFrameTotalsBlock particles in the charge's order and
/// the blocks in order (engine/frame_totals.h), so that an engine summing its blocks in parallel gives the
/// bits the serial sum gives.
struct FrameTotals {
  double gravity_m_s2 = 0;                  ///< the gravity the potential and the gravity torque use. m/s^2
  double mass_kg = 0;                       ///< kg
  double kinetic_J = 0;                     ///< translational + rotational kinetic energy. J
  double potential_J = 0;                   ///< gravitational potential energy relative to z = 0. J
  double angular_momentum_x = 0;            ///< x component of the angular momentum about O (orbital + spin). kg m^2/s
  double gravity_torque_x = 0;              ///< x component of the torque of gravity about O, -g sum m y. N m
  Eigen::Vector3d mass_moment{0, 0, 0};     ///< sum of m r. kg m
  // Over the particles whose position, velocity and spin are finite:
  bool finite = true;                       ///< every particle's are
  double translational_kinetic_J = 0;       ///< J
  double max_speed2 = 0;                    ///< largest |v|^2. m^2/s^2
  std::int32_t fastest = -1;                ///< charge index of the first particle of that speed in the summing order (the charge's; the DEM's own)
  double max_ball_speed2 = 0;               ///< largest |v|^2 of a ball. m^2/s^2
  std::int32_t fastest_ball = -1;           ///< charge index of the first ball of that speed, as `fastest`
  double max_radial2 = 0;                   ///< largest y^2 + z^2. m^2
  double max_abs_x = 0;                     ///< largest |x|. m
  // Over the balls (the charge's first props->balls particles), finite or not (ChargeMotion, ChargeProfile):
  double ball_speed_sum_m_s = 0;            ///< sum of |v|. m/s
  std::int32_t airborne_balls = 0;          ///< balls touching nothing: no ball, no wall (coal does not hold a ball up)
  std::int32_t airborne_above_axis = 0;     ///< of them, those above the mill axis (z > 0): cataracting
  double highest_airborne_z_m = -1e300;     ///< highest z of those. m
  std::int64_t contact_sum = 0;             ///< sum of the particles' contact counts (a pair counts at both)
};

struct Frame {
  std::int64_t step = 0;        ///< steps taken so far
  double time_s = 0;            ///< simulated time; t = 0 when the drum starts to turn (settling is t < 0). s
  double dt_s = 0;              ///< time step of the step that produced this frame. s
  double drum_angle_rad = 0;    ///< drum rotation since t = 0, positive in the rotation direction. rad
  double drum_speed_rad_s = 0;  ///< drum angular speed during the step (>= 0; the vector is (-speed, 0, 0)). rad/s

  std::shared_ptr<const ParticleProps> props;  ///< radius, mass, species
  std::vector<Eigen::Vector3d> position_m;     ///< particle centres. m
  std::vector<Eigen::Vector3d> velocity_m_s;   ///< m/s
  std::vector<Eigen::Vector3d> omega_rad_s;    ///< particle angular velocity. rad/s
  std::vector<std::uint16_t> contacts;         ///< number of touching neighbours and walls of each particle
  /// The same, counting only balls and walls: contacts with coal left out (a coal sphere is ~1/100 of a
  /// ball's mass, so a ball that touches only coal still flies; the tracker uses this).
  std::vector<std::uint16_t> ball_wall_contacts;
  /// Contact fields of each particle, of the step's last force evaluation, filled only when the scene asks
  /// (outputs.particle_forces; empty otherwise). docs/particle_fields.md
  std::vector<double> contact_force_N;  ///< |sum of the contact forces on the particle| (walls included, gravity not). N
  std::vector<double> normal_force_N;   ///< sum over its contacts of the normal force's magnitude. N
  /// Mean stress of the particle, p = -tr(sigma)/3 with sigma = (1/V) sum_c l_c (x) F_c (Love-Weber: l_c from the
  /// centre to contact c, F_c the force of c on the particle, V the sphere's volume); compression > 0. Pa
  std::vector<double> pressure_Pa;

  /// x component of the torque the charge exerts on the drum during the step, from the contact
  /// impulses (normal and friction) about the mill axis. Positive opposes the drum's rotation, so the
  /// drive power is drum_torque_Nm * drum_speed_rad_s. N m
  double drum_torque_Nm = 0;
  std::vector<WallContact> wall_contacts;  ///< particle-drum contacts of the step

  double max_overlap_m = 0;                ///< deepest particle-particle or particle-wall overlap. m
  double max_overlap_rel = 0;              ///< that overlap / the smaller radius of the pair. 1
  std::int32_t max_overlap_particle = -1;  ///< a particle of the deepest overlap
  /// Every touching contact of the step by pair type and depth (relative to the smaller radius). Both
  /// engines fill it every step; observe/overlap_meter.h sums it over the statistics window.
  OverlapHistogram overlaps;

  CollisionStats collisions;  ///< impacts and dissipation of the step (only when the scene asks)

  /// Totals of this frame, where the engine summed them with its steps (totals_valid; both engines do);
  /// otherwise an observer sums them (frame_totals). Whoever changes a particle of a frame the engine wrote
  /// clears totals_valid.
  FrameTotals totals;
  bool totals_valid = false;
  /// Which parts of the frame are of this step (FrameParts); the others are of an earlier step.
  /// Engine::complete_frame brings the parts an observer asks for up to date.
  FrameParts current = FrameParts::all;

  std::size_t size() const { return position_m.size(); }
};

/// One of a frame's particle fields (outputs.particle_forces) by its name in the .msf and VTK files; in that order.
struct ParticleField {
  const char* name;
  std::vector<double> Frame::*values;
};
inline constexpr ParticleField kParticleFields[3] = {
    {"contact_force_N", &Frame::contact_force_N}, {"normal_force_N", &Frame::normal_force_N}, {"pressure_Pa", &Frame::pressure_Pa}};

/// Frame::pressure_Pa of a sphere of radius r from the sum over its contacts of -l.F (N m): p = sum / (3 V),
/// V = 4/3 pi r^3. Pa
inline double mean_stress_Pa(double minus_l_dot_F_Nm, double radius_m) {
  return minus_l_dot_F_Nm / (4 * std::numbers::pi * radius_m * radius_m * radius_m);
}

/// Whether the frame's entries of `particle` (a charge index) are of its step.
inline bool particle_current(const Frame& f, int particle) {
  return f.current == FrameParts::all || (f.current == FrameParts::balls && particle < f.props->balls);
}

}  // namespace millsim
