// Observer: reads frames, owns only its accumulators, writes its files and publishes its measurements at the end.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "engine/drum_geometry.h"
#include "engine/engine.h"
#include "engine/frame.h"
#include "observe/flight_tracker.h"
#include "observe/measurements.h"
#include "scene/scene.h"
#include "util/output.h"
#include "util/state_archive.h"

namespace millsim {

/// What every observer may know about the run besides the frames.
struct RunContext {
  const Scene& scene;
  const DrumGeometry& geometry;
  EngineInfo engine;
  std::string out_dir;  ///< "" = write no files (summary fields only)
  /// The run's one flight tracker, fed every frame before the observers see it (the tracker and the
  /// impact map read the same flights). nullptr: an observer that needs one keeps its own.
  const FlightTracker* flights = nullptr;
};

class Observer {
 public:
  virtual ~Observer() = default;
  /// Called once with the initial frame (before the first step).
  virtual void begin(const RunContext& ctx, const Frame& initial) {
    (void)ctx;
    (void)initial;
  }
  /// Called after every step.
  virtual void observe(const Frame& f) = 0;
  /// What observe(f) will read of f (FrameParts): its totals and scalars only, the balls and wall contacts too,
  /// or the whole frame (the default). Asked after every step, with f's scalars and totals current; the runner
  /// then completes the frame to the most its observers ask.
  virtual FrameParts reads(const Frame& f) const {
    (void)f;
    return FrameParts::all;
  }
  /// Writes the observer's files (when ctx.out_dir is set) and publishes its measurements (names from
  /// measurement_catalogue.h).
  /// `partial` is true when the run ended early (interrupted or stopped by a health check).
  virtual void finish(Measurements& summary, bool partial) = 0;
  /// Called once every observer's finish() has run, with the summary they all published: for an output
  /// that shows another observer's measurement (the vibration figure marks the tracker's theta_B), so that
  /// it does not depend on the order the observers were added in. Default: nothing.
  virtual void after_finish(const Measurements& summary, bool partial) {
    (void)summary;
    (void)partial;
  }

  /// Checkpoints (run/runner.h). An observer that can be checkpointed writes in save() everything begin()
  /// and observe() have accumulated, the text of the files it writes as it goes included; when a run
  /// resumes, resume() takes the place of begin(): the same set-up without acting on the frame (it was
  /// observed before the checkpoint), then the saved state read back in the order save() wrote it.
  /// A run with an observer that cannot be checkpointed writes no checkpoints.
  virtual bool checkpointable() const { return false; }
  virtual void save(StateWriter& w) const {
    (void)w;
    throw std::logic_error("this observer cannot be checkpointed");
  }
  virtual void resume(const RunContext& ctx, const Frame& f, StateReader& r) {
    (void)ctx, (void)f, (void)r;
    throw std::logic_error("this observer cannot be checkpointed");
  }
};

/// Checkpoint helpers for a file an observer writes as it goes: its text so far, and on resume the file
/// opened again at `path` holding that text (nullptr stays nullptr: a run without files).
inline void save_open_file(StateWriter& w, const char* name, const std::unique_ptr<AtomicFile>& file) {
  w.put(name, file ? file->text_so_far() : std::string());
}
inline void resume_open_file(StateReader& r, const char* name, std::unique_ptr<AtomicFile>& file) {
  std::string text;
  r.get(name, text);
  if (!file) return;
  const std::string path = file->path();
  file.reset();  // the same temporary name: remove the old one before the new one opens it
  file = std::make_unique<AtomicFile>(path);
  file->stream() << text;
}

/// The flight-tracker settings of a scene (shell radius, gravity, what holds a ball; the shell layer).
inline FlightTrackerSettings flight_tracker_settings(const Scene& scene) {
  FlightTrackerSettings s;
  s.shell_radius_m = scene.mill.radius_m;
  s.gravity_m_s2 = scene.run.gravity_m_s2;
  s.coal_holds = scene.outputs.tracker_contacts != TrackerContacts::BallsWalls;
  s.coal_ends_flight = scene.outputs.tracker_contacts == TrackerContacts::All;
  return s;
}

/// The flight tracker an observer reads: the run's (ctx.flights), or, for an observer driven without the
/// runner (tests), one made in `own`, which that observer then feeds itself.
inline const FlightTracker* run_or_own_flights(const RunContext& ctx, std::unique_ptr<FlightTracker>& own) {
  if (ctx.flights) return ctx.flights;
  own = std::make_unique<FlightTracker>(flight_tracker_settings(ctx.scene));
  return own.get();
}

/// Time-window helper: true when t lies in the statistics window (after the scene's start-up interval).
inline bool in_statistics_window(const Scene& s, double t) { return t >= s.run.startup_s; }

}  // namespace millsim
