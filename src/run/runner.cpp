#include "run/runner.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <thread>

#include "charge/charge.h"
#include "engine/drum_geometry.h"
#include "engine/engine.h"
#include "observe/charge_motion.h"
#include "observe/charge_profile.h"
#include "observe/frame_writer.h"
#include "observe/health_monitor.h"
#include "observe/power_meter.h"
#include "observe/shell_impact_map.h"
#include "observe/shell_sensor.h"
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
  void finish(Measurements&, bool) override {}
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

}  // namespace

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
  std::vector<std::unique_ptr<Observer>> owned;
  std::vector<Observer*> observers = {&health};
  if (flights) observers.push_back(flights.get());  // after the health check, before the tracker and the impact map
  observers.insert(observers.end(), {&power, &motion});
  const auto add = [&](std::unique_ptr<Observer> o) {
    observers.push_back(o.get());
    owned.push_back(std::move(o));
  };
  if (scene.outputs.frames_every_s > 0 && !opt.out_dir.empty()) add(std::make_unique<FrameWriter>());
  if (scene.outputs.tracker) add(std::make_unique<Tracker>());
  if (scene.outputs.profile) add(std::make_unique<ChargeProfile>());
  if (scene.outputs.shell_impacts) add(std::make_unique<ShellImpactMap>());
  if (scene.outputs.shell_sensor) add(std::make_unique<ShellSensor>());
  for (Observer* o : opt.extra_observers) observers.push_back(o);

  const Frame& initial = engine->frame();
  for (Observer* o : observers) o->begin(ctx, initial);

  RunOutcome out;
  const double t_end = scene.run.duration_s;
  const double dt = ctx.engine.dt_s;
  const auto wall0 = std::chrono::steady_clock::now();
  ProgressBar bar(initial.time_s, t_end, opt.progress);
  try {
    while (engine->frame().time_s < t_end - 0.5 * dt) {
      if (interrupt_requested()) {
        out.interrupted = out.partial = true;
        break;
      }
      engine->step();
      const Frame& f = engine->frame();
      for (Observer* o : observers) o->observe(f);
      bar.update(f.time_s);
    }
  } catch (const RunError& e) {
    out.failed = out.partial = true;
    out.failure = e.what();
  }
  bar.done();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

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
    m["started_utc"] = utc_now();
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
