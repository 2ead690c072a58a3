// FlightTracker: finds the flights of outermost-layer balls in a sequence of frames.
//
// The outermost layer (FlightTrackerSettings::layer) is either the shell layer, a ball touching the shell
// or a lifter or with its surface within one ball diameter of the shell, or the outer ball layer, a ball
// with no other ball outboard of it (so one carried on layers of coal counts); either only on the rising
// side (0 <= theta < 180 deg). While such a ball touches something it rides; when it next touches nothing
// it has detached (the paper's sign: v_y becomes constant) and a flight begins; the flight ends at its first
// contact. Whether coal counts is FlightTrackerSettings::coal_holds (for riding) and coal_ends_flight (for
// the end of a flight); balls and the drum always count. D is where |v_z| peaks at the end of the flight while the ball
// falls (the paper's sign, the frame before or at the first contact), B = R D / |D| the nearest shell
// point. Flights shorter than a fifth of sqrt(R/g) are rattle within the charge, and flights that end
// before the ball falls (it meets a particle on its way up) reach no D: both are dropped.
#pragma once

#include "util/state_archive.h"

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/drum_geometry.h"
#include "engine/frame.h"

namespace millsim {

struct Flight {
  int particle = -1;
  std::int32_t padding0_ = 0;  ///< zero: checkpoints copy the struct's bytes (same state, same bytes)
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
  std::uint8_t padding1_[6] = {};  ///< zero, as padding0_
  double apex_z_m = 0;          ///< highest point of the flight. m
  double flight_time_s = 0;     ///< t_D - t_detach. s
  double drop_height_m = 0;     ///< apex_z - D_z. m
  double impact_speed_m_s = 0;  ///< |v| at D. m/s
  double impact_energy_J = 0;   ///< 1/2 m |v|^2 at D. J
};
// The members' sizes add up to the struct's: no implicit padding, whose bytes a checkpoint would copy unset.
static_assert(sizeof(Flight) == 2 * 4 + 11 * 8 + 5 * 24 + 16 + 2 + 6, "Flight has implicit padding");

/// Which balls form the outermost layer whose flights are tracked.
enum class TrackerLayer {
  Shell,      ///< touching the shell or a lifter, or the surface within one ball diameter of the shell (the paper's)
  OuterBall,  ///< no other ball outboard of it (ball_covered): a ball carried on coal layers counts
};

struct FlightTrackerSettings {
  double shell_radius_m = 0;   ///< R. m
  double gravity_m_s2 = 9.81;  ///< m/s^2
  double min_flight_s = 0;     ///< shorter contact-free spells are not flights (0: 0.2 sqrt(R/g)). s
  /// A contact with coal holds a riding ball (it has not detached); false: only balls and the drum do.
  bool coal_holds = true;
  /// A contact with coal ends a flight; false: only a ball or the drum does (a coal sphere met in the air,
  /// ~1/100 of a ball's mass, does not; D, the peak of |v_z|, still marks where the falling ball is stopped).
  bool coal_ends_flight = false;
  TrackerLayer layer = TrackerLayer::Shell;
};

/// Whether ball j lies outboard of ball i: more than i's radius further from the axis, and its centre
/// within r_i + r_j of the ray from the axis through i's centre (axial offset included). Positions in the
/// mill frame. m
bool ball_outboard(const Eigen::Vector3d& xi, double ri, const Eigen::Vector3d& xj, double rj);

class FlightTracker {
 public:
  explicit FlightTracker(const FlightTrackerSettings& s);
  /// Feeds one frame; completed flights are appended to flights().
  void observe(const Frame& f);
  const std::vector<Flight>& flights() const { return flights_; }
  /// Whether ball i counted as outermost-layer at its last contact.
  bool outermost(int i) const { return i < int(state_.size()) && state_[i].riding; }
  double min_flight_s() const { return min_flight_; }
  /// Checkpoint records under `prefix`: every ball's state (its flight so far) and the flights recorded.
  void save(StateWriter& w, const std::string& prefix = "flight_tracker") const;
  void restore(StateReader& r, const std::string& prefix = "flight_tracker");

 private:
  /// Whether some ball of the frame lies outboard of ball i (ball_outboard); indexes the frame's balls by
  /// angle and axial position the first time a frame asks.
  bool ball_covered(const Frame& f, int i);
  void index_balls(const Frame& f);

  struct BallState {
    bool riding = false;  // outermost layer at the last frame with contacts (OuterBall: on the rising side; outboard balls checked at detachment)
    bool flying = false;  // in a flight that began from the outermost layer
    Flight f;             // the flight being recorded
    double peak_vz = -1;  // largest |v_z| while falling so far in this flight (-1: not falling yet)
  };
  /// A flying ball's frame: D follows the peak of |v_z| while it falls; returns false while the flight goes on.
  bool flight_ends(BallState& b, const Frame& f, int i, bool touch_all, bool ends) const;
  /// Closes ball i's flight at this frame and keeps it when it is one (long enough, fell to D).
  void land(BallState& b, const Frame& f, int i);
  /// Whether a ball that touches what holds it rides the outermost layer.
  bool rides(const Frame& f, int i) const;
  /// Starts ball i's flight at this frame (it has just detached).
  static void start_flight(BallState& b, const Frame& f, int i);
  FlightTrackerSettings s_;
  double min_flight_ = 0;
  std::vector<BallState> state_;
  std::vector<char> wall_touch_;
  std::vector<Flight> flights_;
  // The outer-ball layer's index of one frame: balls on the rising side in cells of angle and axial position.
  // The index is rebuilt at most every kIndexRefresh_s of simulated time: a ball moves less than
  // kIndexSlack_m in that time, and the search reaches that much further to make up for it.
  static constexpr double kIndexRefresh_s = 1e-3, kIndexSlack_m = 0.02;
  double indexed_time_s_ = -1e300;  // time of the frame last indexed. s
  double cell_angle_rad_ = 0, cell_x_m_ = 0, x0_m_ = 0, max_radius_m_ = 0;
  int n_angle_ = 0, n_x_ = 0;
  std::vector<int> cell_start_, cell_items_;
};

}  // namespace millsim
