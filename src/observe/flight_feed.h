// FlightFeed: feeds the run's one flight tracker (RunContext::flights) each frame, before the tracker and the
// impact map read its flights; it publishes nothing itself.
#pragma once

#include "observe/flight_tracker.h"
#include "observe/observer.h"

namespace millsim {

struct FlightFeed final : Observer {
  explicit FlightFeed(const FlightTrackerSettings& s) : tracker(s) {}
  void observe(const Frame& f) override { tracker.observe(f); }
  FrameParts reads(const Frame&) const override { return FrameParts::balls; }  ///< the balls and the wall contacts
  void finish(Measurements&, bool) override {}
  bool checkpointable() const override { return true; }
  void save(StateWriter& w) const override { tracker.save(w); }
  void resume(const RunContext&, const Frame&, StateReader& r) override { tracker.restore(r); }
  FlightTracker tracker;
};

}  // namespace millsim
