// Engine: the common interface of the Bullet engine and the spring-dashpot DEM engine.
// An engine takes the scene and the particle list and steps; after each step it exposes one Frame.
#pragma once

#include <memory>
#include <string>

#include "charge/charge.h"
#include "engine/frame.h"
#include "scene/scene.h"
#include "util/state_archive.h"

namespace millsim {

/// Facts about an engine instance, for manifests and reports.
struct EngineInfo {
  std::string name;       ///< "bullet" or "dem"
  std::string precision;  ///< "float32" or "float64"
  int threads = 1;        ///< threads the engine steps with
  double dt_s = 0;        ///< time step in use. s
  std::string dt_rule;    ///< how dt was chosen ("scene", or the automatic rule)
  std::string settings;   ///< one line of the settings that matter for accuracy
};

class Engine {
 public:
  virtual ~Engine() = default;
  /// Advances one time step; the drum is at rest while time < 0, then turns at the scene's speed.
  virtual void step() = 0;
  /// The state after the last step (before the first step: the initial state).
  virtual const Frame& frame() const = 0;
  virtual EngineInfo info() const = 0;

  /// Brings `parts` of the frame (FrameParts) up to the last step; the runner calls it after every step with
  /// the most any observer reads (Observer::reads). A step may leave the parts no one asked for as they were
  /// (Frame::current says which are of the step): an engine may learn from these requests what its next steps
  /// need not copy. One whose frame costs nothing extra keeps every frame whole (the default).
  virtual void complete_frame(FrameParts parts) { (void)parts; }

  /// Checkpoints (io/checkpoint_file.h). An engine that can be checkpointed writes everything its next
  /// steps depend on, and restores it into a freshly built engine of the same scene and charge.
  virtual bool checkpointable() const { return false; }
  virtual void save_state(StateWriter& w) const;  ///< throws std::logic_error unless checkpointable()
  virtual void restore_state(StateReader& r);     ///< likewise; InputError when the records do not fit
  /// What restore_state cannot bring back, for the manifest; "" = a resumed run continues bit for bit.
  virtual std::string restore_caveat() const { return ""; }
};

/// The frame's state records (everything but the particle properties), for the engines' checkpoints;
/// restore_frame checks the particle count against the frame's.
void save_frame(StateWriter& w, const Frame& f);
void restore_frame(StateReader& r, Frame& f);

/// Builds the engine the scene asks for (scene.engine.kind). Throws InputError for settings the engine
/// refuses (e.g. a DEM time step above the stable limit).
std::unique_ptr<Engine> make_engine(const Scene& scene, const Charge& charge);

/// The time step an engine runs with and how it was chosen (EngineInfo::dt_s and dt_rule).
struct EngineStep {
  double dt_s = 0;      ///< time step. s
  std::string dt_rule;  ///< "scene ...", or the automatic rule
};
/// Checks, without building it, what make_engine(scene, charge) would refuse: throws the same InputError
/// (e.g. a DEM time step above the stable limit), else returns the step the engine would run with.
/// Commands that run several scenes check every one before the first starts.
EngineStep check_engine(const Scene& scene, const Charge& charge);

/// Particle properties of a built charge.
std::shared_ptr<const ParticleProps> make_props(const Charge& charge);

/// Sets the first frame's time, drum angle and drum speed: the scene's start (-run.settle_s or 0) with the
/// drum at rest at angle 0, or, for a charge that continues a turning one (Charge::turning), its time and
/// angle at the speed of that time. Both engines start their frame with it.
void start_frame_clock(Frame& frame, const Scene& scene, const Charge& charge);

/// Turns the frame's drum through one step of dt starting at the frame's time, at the speed of the step's
/// midpoint (Scene::drum_speed_at), and records that speed in the frame. Both engines step the drum with it.
/// Returns the speed. rad/s
double advance_drum(Frame& frame, const Scene& scene, double dt_s);

/// Highest speed a particle can physically reach in the mill: the shell speed plus a free fall across
/// the diameter, sqrt((omega R)^2 + 2 g 2R). m/s
double physical_speed_bound(const Scene& scene);

}  // namespace millsim
