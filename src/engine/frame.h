// Frame: what an engine exposes after each step. Observers (trackers, writers, the renderer) read frames
// only and never see Bullet or the spring-dashpot engine. Mill frame and units as in scene/scene.h.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "scene/scene.h"

namespace millsim {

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
  Eigen::Vector3d point_m{0, 0, 0};                ///< contact point on the wall, mill frame. m
  Eigen::Vector3d normal{0, 0, 0};                 ///< unit normal from the wall towards the particle
  double normal_impulse_Ns = 0;                    ///< normal impulse on the particle over the step (>= 0). N s
  Eigen::Vector3d tangential_impulse_Ns{0, 0, 0};  ///< friction impulse on the particle over the step. N s
  double overlap_m = 0;                            ///< penetration depth (> 0 when overlapping). m
};

/// The state after one step.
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

  /// x component of the torque the charge exerts on the drum during the step, from the contact
  /// impulses (normal and friction) about the mill axis. Positive opposes the drum's rotation, so the
  /// drive power is drum_torque_Nm * drum_speed_rad_s. N m
  double drum_torque_Nm = 0;
  std::vector<WallContact> wall_contacts;  ///< particle-drum contacts of the step

  double max_overlap_m = 0;                ///< deepest particle-particle or particle-wall overlap. m
  double max_overlap_rel = 0;              ///< that overlap / the smaller radius of the pair. 1
  std::int32_t max_overlap_particle = -1;  ///< a particle of the deepest overlap

  std::size_t size() const { return position_m.size(); }
};

}  // namespace millsim
