// Charge builder: the particle list of one slice of the mill, built from the scene and its seed.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "scene/scene.h"
#include "scene/static_bed.h"

namespace millsim {

/// One particle as built (initial state: at rest).
struct Particle {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< centre, mill frame. m
  double radius_m = 0;                                   ///< m
  double mass_kg = 0;                                    ///< kg
  Species species = Species::Ball;
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();  ///< initial velocity (the builder leaves 0; a settled bed sets it). m/s
  double inertia_kg_m2 = 0;  ///< moment of inertia; 0 = a solid sphere, 2/5 m r^2 (tests set a huge one to stop rolling). kg m^2
  Eigen::Vector3d omega_rad_s = Eigen::Vector3d::Zero();  ///< initial angular velocity (0, or a settled bed's). rad/s
};

/// One size class of the built charge: its target and what it got (psd.csv; docs/size_distributions.md).
struct SizeClassReport {
  double diameter_lo_m = 0;   ///< smallest diameter of the class. m
  double diameter_hi_m = 0;   ///< largest (= lo for a single size). m
  double target_fraction = 0; ///< the scene's share of the species' mass. 1
  double target_kg = 0;       ///< that share of the slice's target mass. kg
  double built_kg = 0;        ///< mass of the built particles of the class. kg
  long count = 0;             ///< built particles of the class
};

/// What the builder made, for reports.
struct ChargeReport {
  int balls = 0;                    ///< number of steel balls in the slice
  int coal = 0;                     ///< number of coal particles in the slice
  double ball_mass_kg = 0;          ///< built ball mass. kg
  double ball_target_kg = 0;        ///< ball load x slice / length. kg
  double coal_mass_kg = 0;          ///< built coal mass. kg
  double coal_target_kg = 0;        ///< coal mass of the slice from Eq. (1). kg
  double ball_bulk_m3 = 0;          ///< bulk volume of the slice's balls. m^3
  double coal_bulk_m3 = 0;          ///< bulk volume of the slice's coal. m^3
  double ball_diameter_mean_m = 0;  ///< number-mean ball diameter. m
  double initial_top_z_m = 0;       ///< highest particle top of the loose initial packing. m
  double ball_spread = 1;           ///< ball lattice spacing over the closest loose one (> 1: spread for premixed coal). 1
  StaticBed bed;                    ///< static bed of the full mill at the scene's fill level
  std::vector<SizeClassReport> ball_classes;  ///< the balls' size classes (one for a uniform range)
  std::vector<SizeClassReport> coal_classes;  ///< the coal's (one for a single radius; none without coal)
};

/// Where a charge that continues a turning one (run.bed = a frame at t > 0) starts.
struct TurningStart {
  double time_s = 0;          ///< the frame's time. s
  double drum_angle_rad = 0;  ///< the frame's drum angle since t = 0, in the rotation direction. rad
};

struct Charge {
  std::vector<Particle> particles;  ///< balls first, then coal
  ChargeReport report;
  /// Set when run.bed is a frame of a turning charge: the run continues it from there. Otherwise the run's
  /// first frame is at Scene::start_time_s() with the drum at angle 0.
  std::optional<TurningStart> turning;

  /// Time of the run's first frame: the turning charge's, or Scene::start_time_s(). s
  double start_time_s(const Scene& s) const { return turning ? turning->time_s : s.start_time_s(); }
  /// Drum angle of the run's first frame, in the rotation direction. rad
  double start_drum_angle_rad() const { return turning ? turning->drum_angle_rad : 0.0; }
};

/// Builds the slice's particles: ball count from the load x slice / length, sizes sampled with the
/// scene's seed, coal count from Eq. (1), then a loose non-overlapping packing (FCC lattice sites filled
/// from the bottom, balls first) inside the shell, clear of lifters and end walls. The coal goes on top of
/// the balls (charge.coal.placement = stacked), or into the gaps of a ball lattice spread just enough to hold
/// it all (premixed).
/// Same scene and seed -> the same list. Throws InputError when the charge does not fit.
Charge build_charge(const Scene& scene);

/// Radius of the circle that particles may occupy initially: inside the shell and below lifter tips. m
double free_radius(const MillSpec& mill);

}  // namespace millsim
