// Sweep: the runs of a command that runs many scenes into one folder (study, calibrate, liners,
// convergence, crosscheck). Each run is a scene with --set overrides and an output directory; the sweep
// gives runs of the same mill, charge and contact laws one settled bed (run/shared_bed.h), decides for each
// what an earlier invocation left in its directory is worth (run/run_reuse.h: keep a finished run, resume a
// checkpointed one, start any other over), launches the rest `jobs` at a time, costliest first, and reads
// their summaries back. How a run is launched is a RunLauncher: `millsim run` in a child process
// (child_process_launcher), the runner in this process (in_process_launcher), or a stand-in in tests.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "observe/measurements.h"
#include "util/process_launcher.h"
#include "run/run_reuse.h"
#include "run/runner.h"
#include "scene/scene.h"

namespace millsim {

/// One run of a sweep: what to run, and (filled by run_sweep and read_sweep_summaries) how it went.
struct SweepRun {
  std::string name;               ///< label in the progress lines
  std::string scene_path;         ///< scene file
  std::vector<std::string> sets;  ///< --set overrides, section.key=value, applied in order
  std::string out_dir;            ///< the run's output directory; a child's log is out_dir + ".log"
  Scene scene;                    ///< scene_path loaded with sets (its resolved text recognises an earlier run)
  double cost = 0;                ///< expected work, any unit shared by the sweep (sweep_cost); sets the launch order

  int status = -1;                   ///< exit status (-1: not run or killed; 0 when kept)
  double wall_s = 0;                 ///< wall time of this invocation's part of the run (0 when kept). s
  RunReuse reuse = RunReuse::Start;  ///< what was done with an earlier run in out_dir
  bool launched = false;             ///< this invocation launched it
  std::optional<Measurements> summary;  ///< its summary.json (read_sweep_summaries), or the in-process run's
};

/// The overrides that share the cores among `jobs` runs at once: each engine's threads set to the cores /
/// jobs (at least 1); none for one job. engine: "bullet" or "dem".
std::vector<std::string> sweep_thread_sets(const std::string& engine, int jobs);

/// The overrides every run of a sweep measuring the shell gets for `engine`: the DEM's runs simulate the
/// shell's vibration (docs/vibration.md; the reading vibration_peak); Bullet's step (1-2 ms) is too coarse
/// for the shell's modes below 1 kHz and would be refused, so its runs get none. A later --set
/// outputs.vibration.enabled=false turns it off.
std::vector<std::string> sweep_vibration_sets(const std::string& engine);

/// `scene_path` loaded with `sets` (an InputError names the bad override) into a run named `name` writing
/// into out_dir, with the default cost (sweep_cost).
SweepRun make_sweep_run(const std::string& name, const std::string& scene_path, const std::vector<std::string>& sets, const std::string& out_dir);

/// A run's expected work for SweepRun::cost: the particles the scene implies x its simulated time.
double sweep_cost(const Scene& s);

/// The wall time a run cost, all of it: this invocation's when it started it over, else (kept, resumed,
/// or not run: --report-only) what its summary says ("wall_s"; 0 without one). s
double run_wall_s(const SweepRun& run);

/// What a launcher reports of one run.
struct LaunchResult {
  int status = -1;                      ///< exit status: 0 finished, kExitRun a health check stopped it, ...
  bool interrupted = false;             ///< stopped by Ctrl-C or SIGTERM with a checkpoint: the sweep stops
  std::optional<Measurements> summary;  ///< the run's summary when the launcher has it (else read from out_dir)
  std::string log;                      ///< the file holding the run's output ("": none, it went to stderr)
};

/// Runs one run whose reuse is decided: RunReuse::Start into out_dir (cleared by the sweep unless reuse is
/// off), RunReuse::Resume from its checkpoint in out_dir.
using RunLauncher = std::function<LaunchResult(const SweepRun& run)>;

/// `millsim run` of this program in a child process, its output in out_dir + ".log" (appended to when
/// resumed); a stop signal reaches it through the launcher's process group, so it stops with a checkpoint, and
/// it is not started once this process has been asked to stop. `process` starts it (a stand-in in tests).
RunLauncher child_process_launcher(ProcessFn process = launch_process, std::string executable = "");

/// The runner in this process (run_scene) with `base`'s options (progress line, command line), into
/// out_dir, resuming from its checkpoint when told; the summary comes back with it.
RunLauncher in_process_launcher(RunOptions base = {});

/// What a sweep says on stderr as its runs go (one call at a time). The default lines: "  run NAME ..."
/// ("  run NAME (started over: WHY) ..." when its folder held something not kept, "(resumed: WHY)"),
/// "  NAME: kept (WHY, DIR)", "  NAME finished in N s" (with the exit status and log when not 0); a command
/// may say it its own way.
class SweepProgress {
 public:
  virtual ~SweepProgress() = default;
  /// `run` is launched; `why`: the words on its reuse decision (run.reuse says whether it resumes).
  virtual void started(const SweepRun& run, const std::string& why);
  /// `run` is kept as an earlier invocation left it (run.summary read).
  virtual void kept(const SweepRun& run, const std::string& why);
  /// A launched run ended: run.status, run.wall_s and (when the launcher gave it) run.summary are set; `log`
  /// is the launcher's log file ("" none).
  virtual void ended(const SweepRun& run, bool interrupted, const std::string& log);
};

/// How a sweep runs.
struct SweepOptions {
  int jobs = 1;            ///< runs at once (>= 1)
  bool quiet = false;      ///< no progress lines on stderr
  bool restart = false;    ///< start every run over (default: keep finished runs, resume checkpointed ones)
  bool reuse = true;       ///< false: every run starts into out_dir as it is (nothing kept, resumed or cleared)
  bool stop_on_failure = false;  ///< a run that ends with a status other than 0 stops the runs not yet started
  std::string beds_dir;    ///< shared beds kept here ("": every run settles its own charge); settled again with restart
  KeptFilesCheck kept_files;  ///< the files the command's report reads, checked before a finished run is kept (may be empty)
  std::shared_ptr<SweepProgress> progress;  ///< the progress lines (null: the default ones; none when quiet)
};

/// The order the runs start in: costliest first, ties in list order (the last run to start is a short one,
/// so the others' cores idle less at the end).
std::vector<size_t> sweep_launch_order(const std::vector<SweepRun>& runs);

/// Gives `run` the shared bed of its scene under beds_dir (settled now if it is not there or damaged, and
/// settled again when `fresh`; a line on stderr unless quiet): run.bed appended to its sets and its scene
/// reloaded. Nothing changes for a scene with its own run.bed or no settling. Returns whether it changed.
bool use_shared_bed(SweepRun& run, const std::string& beds_dir, bool quiet, bool fresh = false);

/// Runs the sweep: shared beds first (when beds_dir is set), then each run's reuse decided and the rest
/// launched, o.jobs at a time in sweep_launch_order; fills status, wall_s, reuse, launched (and summary for a
/// kept run, or when the launcher gives it). Returns false when a run was interrupted (or failed, with stop_on_failure): the
/// runs not yet started are then not started, and the caller should stop. An exception of a run (its
/// launcher's) stops the runs not yet started and is thrown here, once the runs under way have ended.
bool run_sweep(std::vector<SweepRun>& runs, const SweepOptions& o, const RunLauncher& launch);

/// Reads every run's summary.json not already read. A missing one is a RunError naming `what` run, its
/// exit status and its log; for a run not launched (--report-only) it is missing input (InputError) naming
/// the run's folder and that the run must be run; an entry of an unexpected type, or a summary.json that
/// is no regular file, is bad input naming the file.
void read_sweep_summaries(std::vector<SweepRun>& runs, const std::string& what);

/// The line a command prints when its sweep was interrupted: "PROGRAM: interrupted; the stopped runs left
/// checkpoints: the same command resumes them (finished runs are kept)".
std::string sweep_interrupted_message(const std::string& program);

}  // namespace millsim
