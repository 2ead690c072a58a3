#include "run/run_summary.h"

#include <algorithm>
#include <csignal>

#include "charge/psd_csv.h"
#include "run/interrupt.h"
#include "theory/empirical_power.h"
#include "util/format.h"
#include "util/hash.h"

namespace millsim {
namespace {

/// The run's own facts: what ran, for how long, at what speed.
void put_run_facts(const RunPlan& plan, double wall, Measurements& j) {
  const Scene& scene = plan.scene;
  const EngineInfo& e = plan.context().engine;
  const Frame& last = plan.engine->frame();
  const double dt = e.dt_s;
  j.put_text("scene", scene.name);
  j.put_text("engine", e.name);
  j.put_text("precision", e.precision);
  j.put_count("threads", e.threads);
  j.put_count("balls", plan.charge.report.balls);
  j.put_count("coal", plan.charge.report.coal);
  j.put_count("particles", std::int64_t(plan.charge.particles.size()));
  j.put_number("ball_d50_m", built_d50_m(plan.charge, Species::Ball));
  if (plan.charge.report.coal > 0) j.put_number("coal_d50_m", built_d50_m(plan.charge, Species::Coal));
  j.put_number("slice_length_m", scene.run.slice_length_m);
  j.put_number("dt_s", dt);
  j.put_text("dt_rule", e.dt_rule);
  j.put_count("steps", last.step);
  j.put_number("simulated_s", last.step * dt);
  j.put_number("rotation_s", std::max(0.0, last.time_s));
  j.put_number("wall_s", wall);
  j.put_number("wall_s_per_simulated_s", last.step > 0 ? wall / (last.step * dt) : 0.0);
  j.put_number("particle_steps_per_s", wall > 0 ? double(last.step) * double(plan.charge.particles.size()) / wall : 0.0);
  j.put_number("bond_power_kW", bond_power_kW(scene));
  j.put_number("fraction_of_critical_speed", scene.speed_fraction_critical());
  j.put_count("seed", std::int64_t(scene.run.seed));
}

/// How the run ended.
void put_ending(const RunOutcome& out, const LiveRun& run, double last_time_s, Measurements& j) {
  j.put_flag("partial", out.partial);
  j.put_flag("interrupted", out.interrupted);
  if (out.stopped) j.put_number("stopped_at_s", last_time_s);
  j.put_count("resumed", std::int64_t(run.resumed().size()));
  if (out.interrupted) j.put_text("signal", interrupt_signal_name());
  j.put_flag("failed", out.failed);
  if (out.failed) j.put_text("failure", out.failure);
}

}  // namespace

void summarise_run(const RunPlan& plan, const LiveRun& run, RunOutcome& out) {
  Measurements& j = out.summary;
  put_run_facts(plan, run.wall_s(), j);
  put_ending(out, run, plan.engine->frame().time_s, j);
  for (Observer* o : plan.observers()) o->finish(j, out.partial);
  for (Observer* o : plan.observers()) o->after_finish(j, out.partial);
  out.state_hash = state_hash(plan.engine->frame());
  j.put_text("state_hash", out.state_hash);
}

std::string run_header_line(const std::string& scene_name, const std::string& engine, long long balls, long long coal, double dt_s) {
  return "millsim run: " + scene_name + " (" + engine + ", " + std::to_string(balls) + " balls, " + std::to_string(coal) + " coal, dt = " +
         format_significant(dt_s, 3) + " s)";
}

std::string state_hash(const Frame& f) {
  Fnv1a h;
  for (size_t i = 0; i < f.size(); ++i) {
    h.add(f.position_m[i].data(), 3 * sizeof(double));
    h.add(f.velocity_m_s[i].data(), 3 * sizeof(double));
  }
  return h.hex();
}

}  // namespace millsim
