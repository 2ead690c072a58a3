#include "run/run_plan.h"

#include <cmath>
#include <cstdio>

#include "observe/charge_motion.h"
#include "observe/charge_profile.h"
#include "observe/collision_spectrum.h"
#include "observe/frame_writer.h"
#include "observe/health_monitor.h"
#include "observe/overlap_meter.h"
#include "observe/power_meter.h"
#include "observe/settled_bed_writer.h"
#include "observe/shell_impact_map.h"
#include "observe/shell_sensor.h"
#include "observe/shell_vibration.h"
#include "observe/tracker.h"
#include "run/run_checkpoint.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim {
namespace {

std::unique_ptr<Engine> build_engine(const Scene& scene, const Charge& charge, const RunOptions& opt) {
  return opt.engine_factory ? opt.engine_factory(scene, charge) : make_engine(scene, charge);
}

/// The run's charge: the scene's; for a resumed run without its run.bed, which the checkpoint's state
/// replaces (the bed may have gone, or be a relative path from another working directory).
Charge build_run_charge(const Scene& scene, const RunOptions& opt) {
  if (opt.resume.empty() || scene.run.bed.empty()) return build_charge(scene);
  Scene without_bed = scene;
  without_bed.run.bed.clear();
  return build_charge(without_bed);
}

std::unique_ptr<FlightFeed> build_flights(const Scene& scene) {
  if (!scene.outputs.tracker && !scene.outputs.shell_impacts) return nullptr;
  return std::make_unique<FlightFeed>(flight_tracker_settings(scene));
}

}  // namespace

RunPlan::RunPlan(const Scene& s, const RunOptions& opt)
    : scene(s),
      options(opt),
      charge(build_run_charge(s, opt)),
      engine(build_engine(s, charge, opt)),
      geometry(make_drum_geometry(s)),
      flights_(build_flights(s)),
      ctx_{s, geometry, engine->info(), opt.out_dir, flights_ ? &flights_->tracker : nullptr} {
  if (scene.outputs.shell_sensor) ShellSensor::check_step(ShellSensorSettings{}, engine->info().dt_s);
  if (scene.outputs.vibration.enabled) ShellVibration::check_step(shell_vibration_settings(scene), engine->info().dt_s);
  add_observers();
  check_checkpoints();
  // From the checkpoint's time for a resumed run (its charge was built without the bed's start time).
  check_run_bounds(scene, engine->info().dt_s, resume_from_ ? resume_info_.time_s : engine->frame().time_s, engine->info().dt_rule);
}

void RunPlan::add_observers() {
  const auto add = [&](std::unique_ptr<Observer> o) {
    observers_.push_back(o.get());
    owned_.push_back(std::move(o));
  };
  // The health monitor first; the flight feed after it, before the tracker and the impact map read its flights.
  add(std::make_unique<HealthMonitor>());
  if (flights_) observers_.push_back(flights_.get());
  add(std::make_unique<PowerMeter>());
  add(std::make_unique<ChargeMotion>());
  add(std::make_unique<OverlapMeter>());
  // The outputs the scene asks for (files only with an output directory).
  const bool files = !options.out_dir.empty();
  if (scene.outputs.frames_every_s > 0 && files) add(std::make_unique<FrameWriter>());
  if (scene.outputs.settled_bed && files) add(std::make_unique<SettledBedWriter>());
  if (scene.outputs.tracker) add(std::make_unique<Tracker>());
  if (scene.outputs.profile) add(std::make_unique<ChargeProfile>());
  if (scene.outputs.shell_impacts) add(std::make_unique<ShellImpactMap>());
  if (scene.outputs.shell_sensor) add(std::make_unique<ShellSensor>());
  if (scene.outputs.vibration.enabled) add(std::make_unique<ShellVibration>(shell_vibration_settings(scene)));
  if (scene.outputs.collision_spectrum) add(std::make_unique<CollisionSpectrum>());
  for (Observer* o : options.extra_observers) observers_.push_back(o);
}

void RunPlan::check_checkpoints() {
  // Checkpoints need every part of the run to carry its state.
  const bool files = !options.out_dir.empty();
  can_checkpoint_ = engine->checkpointable() && files;
  for (const Observer* o : observers_) can_checkpoint_ = can_checkpoint_ && o->checkpointable();
  if (scene.outputs.checkpoint_every_s > 0 && !can_checkpoint_ && files)
    throw InputError(scene.where("outputs.checkpoint_every_s") + ": outputs.checkpoint_every_s: this run cannot write checkpoints (" +
                     (engine->checkpointable() ? "a command's own observer carries no checkpoint state" : "engine " + ctx_.engine.name + " has no saved state") +
                     "); allowed: 0 here");
  if (files) checkpoint_path_ = join_path(options.out_dir, kCheckpointName);
  if (options.resume.empty()) return;
  // A resumed run: the checkpoint must be of this scene, engine and set of observers, each able to take it up.
  if (!engine->checkpointable()) throw InputError(options.resume + ": engine " + ctx_.engine.name + " cannot resume a checkpoint");
  for (const Observer* o : observers_)
    if (!o->checkpointable()) throw InputError(options.resume + ": an observer of this run cannot resume a checkpoint");
  resume_from_ = read_checkpoint(options.resume);
  resume_info_ = checkpoint_info(*resume_from_, options.resume);
  check_checkpoint_fits(resume_info_, options.resume, scene, ctx_.engine.name, int(observers_.size()));
}

std::vector<OutputInterval> output_intervals(const Scene& s) {
  const auto& o = s.outputs;
  return {{"outputs.timeseries_every_s", o.timeseries_every_s, true},
          {"outputs.checkpoint_every_s", o.checkpoint_every_s, o.checkpoint_every_s != 0},
          {"outputs.frames_every_s", o.frames_every_s, o.frames_every_s != 0},
          {"outputs.snapshots.every_s", o.snapshots.every_s, o.snapshots.enabled}};
}

void check_run_bounds(const Scene& scene, double dt, double t0, const std::string& dt_rule) {
  const auto fail = [&](const std::string& key, const std::string& what) { throw InputError(scene.where(key) + ": " + key + ": " + what); };
  const auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  const double steps = (scene.run.duration_s - t0) / dt;
  // Blame the step when the scene set it or the engine's rule made it absurdly short (a stiffness of
  // 1e308 N/m), the duration otherwise.
  if (!(dt > 0) || !(steps <= scene.run.max_steps))
    fail(scene.engine.dt_s > 0 || !(dt >= 1e-6) ? "engine.dt_s" : "run.duration_s",
         "settling and rotation (" + num(scene.run.duration_s - t0) + " s) at a step of " + num(dt) + " s (" + dt_rule + ") are " + num(steps) +
             " steps; allowed: at most run.max_steps = " + num(scene.run.max_steps) +
             " (a shorter run, a longer step, or raise run.max_steps if you mean it)");
  // One clock rule for every output interval (observe/sim_clock.h): a clock advances by its interval once per
  // output, so an interval below the step would emit at every step and, far below it, never advance
  // (t + every == t: a loop before the first step that no signal ends). Every interval the run uses
  // (*_every_s; 0 = none where the key allows it) must not be below the step; a default one (timeseries
  // 0.01 s) stands with a longer explicit step (a row per step) but not with one 10 x longer.
  for (const OutputInterval& o : output_intervals(scene)) {
    if (!o.used) continue;
    if (!std::isfinite(o.every_s) || (o.every_s < dt && (scene.key_locations.count(o.key) || o.every_s < 0.1 * dt)))
      fail(o.key, num(o.every_s) + " s is below the time step of the run (" + num(dt) + " s); allowed: " + kIntervalRule + ", here >= " + num(dt) + " s");
  }
}

}  // namespace millsim
