#include "run/live_run.h"

#include <filesystem>
#include <iostream>

#include "run/interrupt.h"
#include "run/run_checkpoint.h"
#include "run/run_files.h"
#include "run/run_summary.h"
#include "util/error.h"
#include "util/output.h"
#include "util/progress.h"

namespace millsim {

LiveRun::LiveRun(RunPlan& plan) : plan_(plan), engine_(*plan.engine), started_(utc_now()) {
  // One writer per output folder, which sweeps the temporary files of dead processes first.
  if (!plan_.options.out_dir.empty()) lock_.emplace(plan_.options.out_dir);
  // A fresh run clears what an earlier run left in its folder (run/run_files.h); a resumed one takes it up.
  if (!plan_.options.out_dir.empty() && !plan_.resume_from()) {
    const std::string line = cleared_run_line(plan_.options.out_dir, clear_earlier_run(plan_.options.out_dir));
    if (!line.empty()) std::cerr << "millsim run: " << line << std::endl;
  }
  begin_or_resume();
  // Checkpoints at the multiples of the interval, not at the start: nothing to save yet.
  const double every = plan_.scene.outputs.checkpoint_every_s, t0 = engine_.frame().time_s;
  if (every > 0) checkpoint_clock_ = SimClock::multiples(t0, every), checkpoint_clock_.tick(t0);
  wall0_ = std::chrono::steady_clock::now();
}

void LiveRun::begin_or_resume() {
  if (!plan_.resume_from()) {
    for (Observer* o : plan_.observers()) o->begin(plan_.context(), engine_.frame());
    return;
  }
  // The engine and every observer take up the saved state, in the order it was written.
  const Checkpoint& c = *plan_.resume_from();
  const std::string& path = plan_.options.resume;
  StateReader r(c.state, path);
  engine_.restore_state(r);
  for (Observer* o : plan_.observers()) o->resume(plan_.context(), engine_.frame(), r);
  if (!r.at_end()) r.fail("(end)", "records left over after the last observer");
  wall_before_ = plan_.resume_info().wall_s;
  started_ = plan_.resume_info().started_utc;
  resumed_ = plan_.resume_info().resumed;
  resumed_.push_back({{"from_time_s", engine_.frame().time_s}, {"from_step", engine_.frame().step}, {"utc", utc_now()}});
}

double LiveRun::wall_s() const { return wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count(); }

void LiveRun::advance(RunOutcome& out) {
  const double t_end = plan_.scene.run.duration_s, dt = plan_.context().engine.dt_s;
  // On a terminal, what runs before the bar starts (the report repeats it first on stdout at the end).
  if (plan_.options.progress) {
    const Frame& f = engine_.frame();
    const long long balls = f.props ? f.props->balls : 0;
    std::cerr << run_header_line(plan_.scene.name, plan_.context().engine.name, balls, (long long)f.size() - balls, dt) << std::endl;
  }
  ProgressBar bar(engine_.frame().time_s, t_end, plan_.options.progress);
  try {
    while (engine_.frame().time_s < t_end - 0.5 * dt) {
      // An interrupt or the stop time ends the run before the next step.
      if (interrupt_requested()) {
        out.interrupted = out.partial = true;
        break;
      }
      if (engine_.frame().time_s >= plan_.options.stop_at_s - 0.5 * dt) {
        out.stopped = out.partial = true;
        break;
      }
      // One step, its frame to the observers, and a checkpoint when one is due.
      const double t_prev = engine_.frame().time_s;
      engine_.step();
      show_frame();
      bar.update(engine_.frame().time_s);
      checkpoint_if_due(t_prev);
    }
  } catch (const OutputError&) {
    throw;  // a file that cannot be written ends the command (exit 3, the reason named), not as a health stop
  } catch (const RunError& e) {
    out.failed = out.partial = true;
    out.failure = e.what();
  }
  bar.done();
}

void LiveRun::show_frame() {
  const Frame& f = engine_.frame();
  FrameParts parts = FrameParts::totals;
  for (const Observer* o : plan_.observers()) parts = std::max(parts, o->reads(f));
  engine_.complete_frame(parts);
  for (Observer* o : plan_.observers()) o->observe(f);
}

void LiveRun::checkpoint_if_due(double t_prev_s) {
  const Frame& f = engine_.frame();
  const double dt = plan_.context().engine.dt_s;
  // None at the end: the run is done.
  if (!(plan_.scene.outputs.checkpoint_every_s > 0) || !plan_.can_checkpoint() || f.time_s >= plan_.scene.run.duration_s - 0.5 * dt) return;
  // Settling ends with the step that reaches t = 0 (within half a step); it takes the clock's tick at 0.
  const bool settled = t_prev_s < -0.5 * dt && f.time_s >= -0.5 * dt;
  bool due = checkpoint_clock_.tick(f.time_s);
  if (settled) {
    checkpoint_clock_.tick(f.time_s + dt);
    due = true;
  }
  if (due) write_checkpoint_now(settled ? kCheckpointSettled : kCheckpointInterval);
}

void LiveRun::write_checkpoint_now(const char* reason) {
  // The whole frame, then the engine's records and each observer's, in the order they are resumed.
  engine_.complete_frame(FrameParts::all);
  StateWriter w;
  engine_.save_state(w);
  for (const Observer* o : plan_.observers()) o->save(w);
  const Frame& f = engine_.frame();
  CheckpointRun run{plan_.context().engine.name, int(plan_.observers().size()), f.step, f.time_s, wall_s(), started_, resumed_, engine_.restore_caveat()};
  write_checkpoint(plan_.checkpoint_path(), Checkpoint{checkpoint_header(plan_.scene, run, reason), w.bytes()});
}

void LiveRun::leave_checkpoint(RunOutcome& out) {
  engine_.complete_frame(FrameParts::all);
  // Before the observers' finish, which closes their open records.
  const std::string& path = plan_.checkpoint_path();
  if (plan_.can_checkpoint() && (out.interrupted || out.stopped)) {
    write_checkpoint_now(out.interrupted ? kCheckpointInterrupted : kCheckpointStopped);
    out.checkpoint = path;
  } else if (!path.empty() && !out.partial) {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  } else if (!path.empty() && std::filesystem::exists(path)) {
    out.checkpoint = path;
  }
}

}  // namespace millsim
