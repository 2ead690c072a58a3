// FlightTracker: finds the flights of outermost-layer balls in a sequence of frames.
//
// A ball is in the outermost layer while it touches the shell or a lifter, or its surface is within one
// ball diameter of the shell, on the rising side (0 <= theta < 180 deg). When such a ball next touches
// nothing at all, it has detached (the paper's sign: v_y becomes constant) and a flight begins; the
// flight ends at its first contact. D is where |v_z| peaks at the end of the flight while the ball falls
// (the paper's sign, the frame before or at the first contact), B = R D / |D| the nearest shell point.
// Flights shorter than a fifth of sqrt(R/g) are rattle within the charge, and flights that end before
// the ball falls (it meets a particle on its way up) reach no D: both are dropped.
#pragma once

#include "util/state_archive.h"

#include <Eigen/Core>
#include <vector>

#include "engine/drum_geometry.h"
#include "engine/frame.h"

namespace millsim {

struct Flight {
  int particle = -1;
  double radius_m = 0, mass_kg = 0;
  double t_detach_s = 0;                     ///< time of the first contact-free frame. s
  Eigen::Vector3d detach_m{0, 0, 0};         ///< detachment point (the ball's centre). m
  Eigen::Vector3d detach_v_m_s{0, 0, 0};     ///< velocity at detachment. m/s
  double detach_theta_deg = 0;               ///< shell angle of the detachment point. deg
  double t_D_s = 0;                          ///< time of D. s
  Eigen::Vector3d D_m{0, 0, 0};              ///< collision point: where |v_z| peaks at the end of the flight. m
  Eigen::Vector3d vD_m_s{0, 0, 0};           ///< velocity at D. m/s
  Eigen::Vector2d B_m{0, 0};                 ///< nearest shell point R (D_y, D_z) / |(D_y, D_z)|. m
  double theta_B_deg = 0;                    ///< shell angle of B. deg
  Eigen::Vector3d first_contact_m{0, 0, 0};  ///< position at the first contact after the flight. m
  bool first_contact_wall = false;           ///< that contact was with the shell or a lifter (else with particles)
  /// D lies below the mill axis (z < 0): the flight ended on the charge or the lower shell, where the
  /// paper's impacts are. A flight that ends above the axis met another ball of the cataracting stream in
  /// the air; it says where the ball left the shell but nothing about where the charge is struck.
  bool lands_below_axis = false;
  double apex_z_m = 0;          ///< highest point of the flight. m
  double flight_time_s = 0;     ///< t_D - t_detach. s
  double drop_height_m = 0;     ///< apex_z - D_z. m
  double impact_speed_m_s = 0;  ///< |v| at D. m/s
  double impact_energy_J = 0;   ///< 1/2 m |v|^2 at D. J
};

struct FlightTrackerSettings {
  double shell_radius_m = 0;   ///< R. m
  double gravity_m_s2 = 9.81;  ///< m/s^2
  double min_flight_s = 0;     ///< shorter contact-free spells are not flights (0: 0.2 sqrt(R/g)). s
};

class FlightTracker {
 public:
  explicit FlightTracker(const FlightTrackerSettings& s);
  /// Feeds one frame; completed flights are appended to flights().
  void observe(const Frame& f);
  const std::vector<Flight>& flights() const { return flights_; }
  /// Whether ball i counted as outermost-layer at its last contact.
  bool outermost(int i) const { return i < int(state_.size()) && state_[i].riding; }
  double min_flight_s() const { return min_flight_; }
  /// Checkpoint records: every ball's state (its flight so far) and the flights recorded.
  void save(StateWriter& w) const;
  void restore(StateReader& r);

 private:
  struct BallState {
    bool riding = false;  // outermost layer at the last frame with contacts
    bool flying = false;  // in a flight that began from the outermost layer
    Flight f;             // the flight being recorded
    double peak_vz = -1;  // largest |v_z| while falling so far in this flight (-1: not falling yet)
  };
  FlightTrackerSettings s_;
  double min_flight_ = 0;
  std::vector<BallState> state_;
  std::vector<char> wall_touch_;
  std::vector<Flight> flights_;
};

}  // namespace millsim
