#include "run/runner.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <thread>

#include "charge/charge.h"
#include "engine/drum_geometry.h"
#include "engine/engine.h"
#include "io/checkpoint_file.h"
#include "observe/charge_motion.h"
#include "observe/charge_profile.h"
#include "observe/collision_spectrum.h"
#include "observe/frame_writer.h"
#include "observe/health_monitor.h"
#include "observe/overlap_meter.h"
#include "observe/power_meter.h"
#include "observe/shell_impact_map.h"
#include "observe/settled_bed_writer.h"
#include "observe/shell_sensor.h"
#include "observe/sim_clock.h"
#include "observe/tracker.h"
#include "theory/empirical_power.h"
#include "util/build_info.h"
#include "util/error.h"
#include "util/hash.h"
#include "util/output.h"
#include "util/progress.h"

namespace millsim {
namespace {

/// Feeds the run's one flight tracker (RunContext::flights) each frame; it publishes nothing itself.
struct FlightFeed final : Observer {
  explicit FlightFeed(const FlightTrackerSettings& s) : tracker(s) {}
  void observe(const Frame& f) override { tracker.observe(f); }
  bool reads_coal_every_step() const override { return false; }  // the balls and the wall contacts only
  void finish(Measurements&, bool) override {}
  bool checkpointable() const override { return true; }
  void save(StateWriter& w) const override { tracker.save(w); }
  void resume(const RunContext&, const Frame&, StateReader& r) override { tracker.restore(r); }
  FlightTracker tracker;
};

std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) { g_signal.store(sig); }

std::string utc_now() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

/// Why a checkpoint is written.
const char* const kReasonInterval = "interval";
const char* const kReasonSettled = "end of settling";
const char* const kReasonInterrupt = "interrupted";
const char* const kReasonStop = "stop_at_s";

}  // namespace

CheckpointInfo read_checkpoint_info(const std::string& path) {
  const Checkpoint c = read_checkpoint(path);
  CheckpointInfo i;
  try {
    const auto& h = c.header;
    if (h.at("format").get<int>() != 1) throw InputError(path + ": checkpoint format " + h.at("format").dump() + "; allowed: format 1");
    i.scene_toml = h.at("scene_toml").get<std::string>();
    i.scene_path = h.at("scene_path").get<std::string>();
    i.scene_name = h.at("scene_name").get<std::string>();
    i.engine = h.at("engine").get<std::string>();
    i.time_s = h.at("time_s").get<double>();
    i.duration_s = h.at("duration_s").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": checkpoint header lacks a field (" + e.what() + "); allowed: a checkpoint.msc written by millsim run");
  }
  return i;
}

void install_interrupt_handler() {
  // SIGTERM (timeout, batch schedulers, docker stop) ends a run as Ctrl-C does. SA_RESETHAND: a second
  // signal takes its default action and kills at once (its temporary files end in .tmp.<pid>).
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}
bool interrupt_requested() { return g_signal.load() != 0; }
int interrupt_signal() { return g_signal.load(); }
int interrupted_exit_status() { return 128 + (g_signal.load() ? g_signal.load() : SIGINT); }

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
  // Output clocks advance by their interval once per output: an interval below the step would emit at
  // every step and, far below it, stop advancing (t + every == t). An interval the scene sets must not be
  // below the step; a default one (timeseries 0.01 s) stands with a longer explicit step (a row per step).
  const auto interval = [&](const char* key, double every) {
    if (every < dt && (scene.key_locations.count(key) || every < 0.1 * dt))
      fail(key, num(every) + " s is below the time step of the run (" + num(dt) + " s); allowed: an interval >= " + num(dt) + " s");
  };
  interval("outputs.timeseries_every_s", scene.outputs.timeseries_every_s);
  if (scene.outputs.frames_every_s > 0) interval("outputs.frames_every_s", scene.outputs.frames_every_s);
  if (scene.outputs.snapshots.enabled) interval("outputs.snapshots.every_s", scene.outputs.snapshots.every_s);
}

std::string state_hash(const Frame& f) {
  Fnv1a h;
  for (size_t i = 0; i < f.size(); ++i) {
    h.add(f.position_m[i].data(), 3 * sizeof(double));
    h.add(f.velocity_m_s[i].data(), 3 * sizeof(double));
  }
  return h.hex();
}

RunOutcome run_scene(const Scene& scene, const RunOptions& opt) {
  // Everything that can refuse the input happens before the output directory is created.
  const Charge charge = build_charge(scene);
  std::unique_ptr<Engine> engine = opt.engine_factory ? opt.engine_factory(scene, charge) : make_engine(scene, charge);
  const DrumGeometry geometry = make_drum_geometry(scene);
  check_run_bounds(scene, engine->info().dt_s, engine->frame().time_s, engine->info().dt_rule);
  if (scene.outputs.shell_sensor) ShellSensor::check_step(ShellSensorSettings{}, engine->info().dt_s);
  if (!opt.out_dir.empty()) make_output_dir(opt.out_dir);
  // One flight tracker for the run, shared by the tracker and the impact map.
  std::unique_ptr<FlightFeed> flights;
  if (scene.outputs.tracker || scene.outputs.shell_impacts) flights = std::make_unique<FlightFeed>(flight_tracker_settings(scene));
  RunContext ctx{scene, geometry, engine->info(), opt.out_dir, flights ? &flights->tracker : nullptr};

  // Observers the scene asks for; the health monitor first, so a bad frame stops the run before others see it.
  HealthMonitor health;
  PowerMeter power;
  ChargeMotion motion;
  OverlapMeter overlaps;
  std::vector<std::unique_ptr<Observer>> owned;
  std::vector<Observer*> observers = {&health};
  if (flights) observers.push_back(flights.get());  // after the health check, before the tracker and the impact map
  observers.insert(observers.end(), {&power, &motion, &overlaps});
  const auto add = [&](std::unique_ptr<Observer> o) {
    observers.push_back(o.get());
    owned.push_back(std::move(o));
  };
  if (scene.outputs.frames_every_s > 0 && !opt.out_dir.empty()) add(std::make_unique<FrameWriter>());
  if (scene.outputs.settled_bed && !opt.out_dir.empty()) add(std::make_unique<SettledBedWriter>());
  if (scene.outputs.tracker) add(std::make_unique<Tracker>());
  if (scene.outputs.profile) add(std::make_unique<ChargeProfile>());
  if (scene.outputs.shell_impacts) add(std::make_unique<ShellImpactMap>());
  if (scene.outputs.shell_sensor) add(std::make_unique<ShellSensor>());
  if (scene.outputs.collision_spectrum) add(std::make_unique<CollisionSpectrum>());
  for (Observer* o : opt.extra_observers) observers.push_back(o);

  // Checkpoints need every part of the run to carry its state.
  bool can_checkpoint = engine->checkpointable() && !opt.out_dir.empty();
  for (Observer* o : observers) can_checkpoint = can_checkpoint && o->checkpointable();
  const double every = scene.outputs.checkpoint_every_s;
  if (every > 0 && !can_checkpoint && !opt.out_dir.empty())
    throw InputError(scene.where("outputs.checkpoint_every_s") + ": outputs.checkpoint_every_s: this run cannot write checkpoints (" +
                     (engine->checkpointable() ? "a command's own observer carries no checkpoint state" : "engine " + ctx.engine.name + " has no saved state") +
                     "); allowed: 0 here");
  const std::string checkpoint_path = opt.out_dir.empty() ? "" : join_path(opt.out_dir, kCheckpointName);

  // A resumed run: the engine and every observer take up the saved state; the wall time carries on.
  double wall_before = 0;
  std::string started = utc_now();
  nlohmann::json resumed = nlohmann::json::array();
  if (!opt.resume.empty()) {
    if (!engine->checkpointable()) throw InputError(opt.resume + ": engine " + ctx.engine.name + " cannot resume a checkpoint");
    const Checkpoint c = read_checkpoint(opt.resume);
    const auto& h = c.header;
    if (h.value("scene_toml", std::string()) != scene.resolved_toml)
      throw InputError(opt.resume + ": the checkpoint was written for another scene (its resolved scene differs from " + scene.source_path +
                       "'s); allowed: resume with the scene the checkpoint holds (millsim run --resume DIR)");
    if (h.value("engine", std::string()) != ctx.engine.name)
      throw InputError(opt.resume + ": written by engine " + h.value("engine", std::string("?")) + ", this run uses " + ctx.engine.name);
    if (h.value("observers", -1) != int(observers.size()))
      throw InputError(opt.resume + ": written by a run with " + std::to_string(h.value("observers", -1)) + " observers, this one has " +
                       std::to_string(observers.size()) + " (a changed command line?)");
    StateReader r(c.state, opt.resume);
    engine->restore_state(r);
    for (Observer* o : observers) {
      if (!o->checkpointable()) throw InputError(opt.resume + ": an observer of this run cannot resume a checkpoint");
      o->resume(ctx, engine->frame(), r);
    }
    if (!r.at_end()) r.fail("(end)", "records left over after the last observer");
    wall_before = h.value("wall_s", 0.0);
    started = h.value("started_utc", started);
    resumed = h.value("resumed", nlohmann::json::array());
    resumed.push_back({{"from_time_s", engine->frame().time_s}, {"from_step", engine->frame().step}, {"utc", utc_now()}});
  } else {
    for (Observer* o : observers) o->begin(ctx, engine->frame());
  }
  const Frame& initial = engine->frame();
  // Frames on demand when no observer reads the particles on most steps (the health monitor, the power meter
  // and the charge motion read the frame's totals): the engine then copies them only for the steps on which
  // an observer asks, for checkpoints and at the end.
  // Otherwise the coal on demand when none reads the coal on most steps (the tracker reads the balls, the
  // charge profile the particles at its ticks): the engine keeps the balls' entries current on every step.
  bool on_demand = true, coal_on_demand = true;
  for (const Observer* o : observers) {
    on_demand = on_demand && !o->reads_particles_every_step();
    coal_on_demand = coal_on_demand && !o->reads_coal_every_step();
  }
  coal_on_demand = coal_on_demand && !on_demand;
  engine->set_frame_on_demand(on_demand);
  engine->set_coal_on_demand(coal_on_demand);

  const auto wall0 = std::chrono::steady_clock::now();
  const auto write_checkpoint_now = [&](const char* reason) {
    engine->complete_frame();
    StateWriter w;
    engine->save_state(w);
    for (const Observer* o : observers) o->save(w);
    const Frame& f = engine->frame();
    Checkpoint c;
    c.header = {{"format", 1},
                {"millsim_version", MILLSIM_VERSION},
                {"git_commit", build_git_commit()},
                {"reason", reason},
                {"written_utc", utc_now()},
                {"started_utc", started},
                {"resumed", resumed},
                {"scene_name", scene.name},
                {"scene_path", scene.source_path},
                {"scene_toml", scene.resolved_toml},
                {"engine", ctx.engine.name},
                {"seed", scene.run.seed},
                {"observers", int(observers.size())},
                {"step", f.step},
                {"time_s", f.time_s},
                {"duration_s", scene.run.duration_s},
                {"wall_s", wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count()},
                {"not_carried", engine->restore_caveat()}};
    c.state = w.bytes();
    write_checkpoint(checkpoint_path, c);
  };
  SimClock checkpoint_clock = every > 0 ? SimClock::multiples(initial.time_s, every) : SimClock();
  if (every > 0) checkpoint_clock.tick(initial.time_s);  // not at the start: nothing to save yet

  RunOutcome out;
  const double t_end = scene.run.duration_s;
  const double dt = ctx.engine.dt_s;
  ProgressBar bar(initial.time_s, t_end, opt.progress);
  try {
    while (engine->frame().time_s < t_end - 0.5 * dt) {
      if (interrupt_requested()) {
        out.interrupted = out.partial = true;
        break;
      }
      if (engine->frame().time_s >= opt.stop_at_s - 0.5 * dt) {
        out.stopped = out.partial = true;
        break;
      }
      const double t_prev = engine->frame().time_s;
      engine->step();
      const Frame& f = engine->frame();
      if (on_demand || coal_on_demand)
        for (const Observer* o : observers)
          if (on_demand ? o->reads_particles(f) : o->reads_coal(f)) {
            engine->complete_frame();
            break;
          }
      for (Observer* o : observers) o->observe(f);
      bar.update(f.time_s);
      if (every > 0 && can_checkpoint && f.time_s < t_end - 0.5 * dt) {  // none at the end: the run is done
        // Settling ends with the step that reaches t = 0 (within half a step); it takes the clock's tick at 0.
        const bool settled = t_prev < -0.5 * dt && f.time_s >= -0.5 * dt;
        bool due = checkpoint_clock.tick(f.time_s);
        if (settled) {
          checkpoint_clock.tick(f.time_s + dt);
          due = true;
        }
        if (due) write_checkpoint_now(settled ? kReasonSettled : kReasonInterval);
      }
    }
  } catch (const RunError& e) {
    out.failed = out.partial = true;
    out.failure = e.what();
  }
  engine->complete_frame();  // the last frame whole, for the observers' finish and the state hash
  bar.done();
  // An interrupted or stopped run leaves its state to resume from (before finish(), which closes the
  // observers' open records); a finished one removes it; a failed one keeps the last good one, if any.
  if (can_checkpoint && (out.interrupted || out.stopped)) {
    write_checkpoint_now(out.interrupted ? kReasonInterrupt : kReasonStop);
    out.checkpoint = checkpoint_path;
  } else if (!checkpoint_path.empty() && !out.partial) {
    std::error_code ec;
    std::filesystem::remove(checkpoint_path, ec);
  } else if (!checkpoint_path.empty() && std::filesystem::exists(checkpoint_path)) {
    out.checkpoint = checkpoint_path;
  }
  const double wall = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  const Frame& last = engine->frame();
  Measurements& j = out.summary;
  j.put_text("scene", scene.name);
  j.put_text("engine", ctx.engine.name);
  j.put_text("precision", ctx.engine.precision);
  j.put_count("threads", ctx.engine.threads);
  j.put_count("balls", charge.report.balls);
  j.put_count("coal", charge.report.coal);
  j.put_count("particles", std::int64_t(charge.particles.size()));
  j.put_number("slice_length_m", scene.run.slice_length_m);
  j.put_number("dt_s", dt);
  j.put_text("dt_rule", ctx.engine.dt_rule);
  j.put_count("steps", last.step);
  j.put_number("simulated_s", last.step * dt);
  j.put_number("rotation_s", std::max(0.0, last.time_s));
  j.put_number("wall_s", wall);
  j.put_number("wall_s_per_simulated_s", last.step > 0 ? wall / (last.step * dt) : 0.0);
  j.put_number("particle_steps_per_s", wall > 0 ? double(last.step) * double(charge.particles.size()) / wall : 0.0);
  j.put_number("bond_power_kW", bond_power_kW(scene));
  j.put_number("fraction_of_critical_speed", scene.speed_fraction_critical());
  j.put_count("seed", std::int64_t(scene.run.seed));
  j.put_flag("partial", out.partial);
  j.put_flag("interrupted", out.interrupted);
  if (out.stopped) j.put_number("stopped_at_s", last.time_s);
  j.put_count("resumed", std::int64_t(resumed.size()));
  if (out.interrupted) j.put_text("signal", interrupt_signal() == SIGTERM ? "SIGTERM" : "SIGINT");
  j.put_flag("failed", out.failed);
  if (out.failed) j.put_text("failure", out.failure);
  for (Observer* o : observers) o->finish(j, out.partial);
  out.state_hash = state_hash(last);
  j.put_text("state_hash", out.state_hash);

  if (!opt.out_dir.empty()) {
    nlohmann::json m;
    m["millsim_version"] = MILLSIM_VERSION;
    m["git_commit"] = build_git_commit();
    m["compiler"] = build_compiler();
    m["bullet_version"] = bullet_version();
    m["host"] = host_name();
    m["build_type"] = MILLSIM_BUILD_TYPE;
    m["bullet_precision"] = MILLSIM_BULLET_PRECISION;
    m["command_line"] = opt.command_line;
    m["started_utc"] = started;
    m["resumed"] = resumed;
    if (!resumed.empty() && !engine->restore_caveat().empty()) m["resume_not_carried"] = engine->restore_caveat();
    m["hardware_threads"] = std::thread::hardware_concurrency();
    m["scene_path"] = scene.source_path;
    m["scene_name"] = scene.name;
    m["seed"] = scene.run.seed;
    m["engine"] = {{"name", ctx.engine.name}, {"precision", ctx.engine.precision}, {"threads", ctx.engine.threads},
                   {"dt_s", ctx.engine.dt_s}, {"dt_rule", ctx.engine.dt_rule},     {"settings", ctx.engine.settings}};
    m["charge"] = {{"balls", charge.report.balls},
                   {"coal", charge.report.coal},
                   {"ball_mass_kg", charge.report.ball_mass_kg},
                   {"coal_mass_kg", charge.report.coal_mass_kg}};
    m["resolved_scene_toml"] = scene.resolved_toml;
    write_file_atomic(join_path(opt.out_dir, "manifest.json"), m.dump(2) + "\n");
    write_file_atomic(join_path(opt.out_dir, "summary.json"), j.to_json().dump(2) + "\n");
  }
  return out;
}

}  // namespace millsim
