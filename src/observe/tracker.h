// Tracker: the outermost-layer ball tracker of the paper (flights, detachment, D, B, theta) and the
// paper's ball C. Writes DIR/flights.csv and DIR/ball_C.csv; adds the flight statistics of the
// statistics window as measurements, the landings split by class (observe/landing_classes.h), and, with
// outputs.tracker_outer_layer, the same for the outer-ball layer (DIR/flights_outer_layer.csv, outer_*).
#pragma once

#include <memory>

#include "observe/flight_tracker.h"
#include "observe/observer.h"
#include "util/output.h"

namespace millsim {

/// The paper's ball C starts at (0, 0.36, -1.71) m in its 1.75 m mill; other mills use the same angle and
/// the same fraction of the radius.
Eigen::Vector2d ball_c_target(double radius_m);

class Tracker final : public Observer {
 public:
  void begin(const RunContext& ctx, const Frame& initial) override;
  void observe(const Frame& f) override;
  FrameParts reads(const Frame&) const override { return FrameParts::balls; }  ///< ball C, its flight tracker and the wall contacts
  void finish(Measurements& summary, bool partial) override;
  bool checkpointable() const override { return true; }
  void save(StateWriter& w) const override;
  void resume(const RunContext& ctx, const Frame& f, StateReader& r) override;

  const FlightTracker& flights() const { return *tracker_; }
  /// Flights whose detachment lies in the statistics window.
  std::vector<Flight> window_flights() const;
  int ball_c() const { return ball_c_; }

 private:
  const Scene* scene_ = nullptr;
  std::string dir_;
  const FlightTracker* tracker_ = nullptr;  // the run's (RunContext::flights) or own_
  std::unique_ptr<FlightTracker> own_;
  std::unique_ptr<FlightTracker> outer_;  // the outer-ball layer (outputs.tracker_outer_layer), fed here
  int ball_c_ = -1;
  std::unique_ptr<AtomicFile> ball_c_csv_;
};

}  // namespace millsim
