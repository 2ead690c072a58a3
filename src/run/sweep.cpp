#include "run/sweep.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <thread>

#include "io/checkpoint_file.h"
#include "run/shared_bed.h"
#include "scene/scene_loader.h"
#include "scene/scene_size.h"
#include "util/error.h"
#include "util/format.h"
#include "util/output.h"

namespace millsim {

std::vector<std::string> sweep_vibration_sets(const std::string& engine) {
  if (engine == "dem") return {"outputs.vibration.enabled=true"};
  return {};
}

std::vector<std::string> sweep_thread_sets(const std::string& engine, int jobs) {
  if (jobs <= 1 || (engine != "dem" && engine != "bullet")) return {};
  return {"engine." + engine + ".threads=" + std::to_string(std::max(1u, std::thread::hardware_concurrency() / unsigned(jobs)))};
}

SweepRun make_sweep_run(const std::string& name, const std::string& scene_path, const std::vector<std::string>& sets, const std::string& out_dir) {
  SweepRun r;
  r.name = name;
  r.scene_path = scene_path;
  r.sets = sets;
  r.out_dir = out_dir;
  r.scene = load_scene(scene_path, sets);
  r.cost = sweep_cost(r.scene);
  return r;
}

double sweep_cost(const Scene& s) { return estimate_scene_size(s).particles() * s.run.duration_s; }

double run_wall_s(const SweepRun& run) {
  if (run.launched && run.reuse == RunReuse::Start) return run.wall_s;
  return run.summary && run.summary->has("wall_s") ? run.summary->number("wall_s") : 0.0;
}

RunLauncher child_process_launcher(ProcessFn process, std::string executable) {
  return [process = std::move(process), exe = std::move(executable)](const SweepRun& j) {
    ProcessSpec p;
    p.argv = {exe.empty() ? self_executable() : exe, "run"};
    if (j.reuse == RunReuse::Resume) {
      p.argv.insert(p.argv.end(), {"--resume", j.out_dir, "--quiet"});
    } else {
      p.argv.insert(p.argv.end(), {j.scene_path, "--quiet", "--out", j.out_dir});
      for (const auto& s : j.sets) p.argv.insert(p.argv.end(), {"--set", s});
    }
    p.log_path = j.out_dir + ".log";
    p.append_log = j.reuse == RunReuse::Resume;
    p.not_after_stop = true;
    const ProcessResult r = process(p);
    LaunchResult out;
    out.status = r.exit_status;
    out.interrupted = r.interrupted();
    out.log = p.log_path;
    return out;
  };
}

RunLauncher in_process_launcher(RunOptions base) {
  return [base = std::move(base)](const SweepRun& j) {
    RunOptions ro = base;
    ro.out_dir = j.out_dir;  // run_scene makes it, once its plan has passed every check
    if (j.reuse == RunReuse::Resume) ro.resume = join_path(j.out_dir, kCheckpointName);
    const RunOutcome r = run_scene(j.scene, ro);
    LaunchResult out;
    out.interrupted = r.interrupted;
    out.status = r.interrupted ? interrupted_exit_status() : r.failed ? kExitRun : 0;
    out.summary = r.summary;
    return out;
  };
}

std::vector<size_t> sweep_launch_order(const std::vector<SweepRun>& runs) {
  std::vector<size_t> order(runs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return runs[a].cost > runs[b].cost; });
  return order;
}

bool use_shared_bed(SweepRun& run, const std::string& beds_dir, bool quiet, bool fresh) {
  if (!run.scene.run.bed.empty() || !(run.scene.run.settle_s > 0)) return false;
  const SharedBed bed = shared_bed(run.scene, beds_dir, fresh);
  if (bed.made && !quiet)
    std::cerr << "  settled a shared bed in " << format_number("%.3g", bed.wall_s) << " s" << (bed.why.empty() ? "" : " (" + bed.why + ")") << ": " << bed.path
              << std::endl;
  run.sets.push_back("run.bed=" + bed.path);
  run.scene = load_scene(run.scene_path, run.sets);
  return true;
}

void SweepProgress::started(const SweepRun& j, const std::string& why) {
  // A run started over says why its folder was not kept (nothing for a new one, or all of them with --restart).
  const bool plain = why.empty() || why == "new" || why == "--restart";
  const std::string note = j.reuse == RunReuse::Resume ? " (resumed: " + why + ")" : plain ? "" : " (started over: " + why + ")";
  std::cerr << "  run " << j.name << note << " ..." << std::endl;
}

void SweepProgress::kept(const SweepRun& j, const std::string& why) { std::cerr << "  " << j.name << ": kept (" << why << ", " << j.out_dir << ")" << std::endl; }

void SweepProgress::ended(const SweepRun& j, bool, const std::string& log) {
  const std::string see = log.empty() ? "" : ", see " + log;
  std::cerr << "  " << j.name << " finished in " << int(j.wall_s) << " s" << (j.status ? " (exit status " + std::to_string(j.status) + see + ")" : "")
            << std::endl;
}

namespace {

/// The key of `scene`'s shared bed ("" for a scene the bed scene cannot be made of: shared_bed refuses it).
std::string shared_bed_key_or_empty(const Scene& scene) {
  try {
    return shared_bed_key(scene);
  } catch (const InputError&) {
    return "";
  }
}

/// What an earlier invocation left in a run's directory is worth (`why`: a few words for the progress line);
/// a kept run's summary is read into j.summary. A checkpoint to resume that was written before its sweep
/// folder moved is given the shared bed where it now lies (or, when it cannot be, the run starts over).
RunReuse decide_reuse(SweepRun& j, const SweepOptions& o, std::string& why) {
  why = o.restart ? "--restart" : "";
  if (o.restart || !o.reuse) return RunReuse::Start;
  ReuseDecision d = decide_run_reuse(j.out_dir, j.scene, o.kept_files);
  why = d.why;
  if (d.reuse == RunReuse::Keep) j.summary = std::move(d.summary);
  if (d.reuse == RunReuse::Resume) try {
      relocate_checkpoint(j.out_dir, j.scene);
    } catch (const std::exception& e) {
      why = std::string("its checkpoint cannot be resumed here: ") + e.what();
      return RunReuse::Start;
    }
  return d.reuse;
}

/// The progress lines of the runs, one at a time (none when quiet).
class SweepLog {
 public:
  explicit SweepLog(const SweepOptions& o) : quiet_(o.quiet), p_(o.progress ? o.progress : std::make_shared<SweepProgress>()) {}
  template <class F>
  void say(F&& f) {
    if (quiet_) return;
    std::lock_guard<std::mutex> lock(io_);
    f(*p_);
  }

 private:
  bool quiet_;
  std::shared_ptr<SweepProgress> p_;
  std::mutex io_;
};

/// Decides and launches one run; returns false when the sweep must stop after it.
bool sweep_one(SweepRun& j, const SweepOptions& o, const RunLauncher& launch, SweepLog& log) {
  std::string why;
  j.summary.reset();  // nothing of an earlier sweep over these runs passes for this one's
  j.launched = false;
  j.reuse = decide_reuse(j, o, why);
  if (j.reuse == RunReuse::Keep) {
    j.status = 0;
    j.wall_s = 0;
    log.say([&](SweepProgress& p) { p.kept(j, why); });
    return true;
  }
  if (j.reuse == RunReuse::Start && o.reuse) {
    std::error_code ec;
    std::filesystem::remove_all(j.out_dir, ec);  // no file of an earlier run may pass for this one's
  }
  log.say([&](SweepProgress& p) { p.started(j, why); });
  const auto s0 = std::chrono::steady_clock::now();
  LaunchResult r = launch(j);
  j.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
  j.status = r.status;
  j.launched = true;
  if (r.summary) j.summary = std::move(r.summary);
  log.say([&](SweepProgress& p) { p.ended(j, r.interrupted, r.log); });
  return !r.interrupted && !(o.stop_on_failure && j.status != 0);
}

}  // namespace

bool run_sweep(std::vector<SweepRun>& runs, const SweepOptions& o, const RunLauncher& launch) {
  if (!o.beds_dir.empty()) {
    std::set<std::string> settled;  // with --restart each bed is settled again once, not once per run
    for (auto& j : runs) {
      const bool shares = j.scene.run.bed.empty() && j.scene.run.settle_s > 0;
      const bool fresh = o.restart && shares && settled.insert(shared_bed_key_or_empty(j.scene)).second;
      use_shared_bed(j, o.beds_dir, o.quiet, fresh);
    }
  }
  const std::vector<size_t> order = sweep_launch_order(runs);
  std::atomic<size_t> next{0};
  std::atomic<bool> stopped{false};
  std::mutex failure_mutex;
  std::exception_ptr failure;  // the first exception of a run, thrown once every worker has ended
  SweepLog log(o);
  auto worker = [&]() {
    for (size_t i; !stopped && (i = next++) < runs.size();) try {
        if (!sweep_one(runs[order[i]], o, launch, log)) stopped = true;
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        stopped = true;
      }
  };
  std::vector<std::thread> pool;
  for (int k = 0; k < std::max(1, std::min<int>(o.jobs, int(runs.size()))); ++k) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return !stopped;
}

void read_sweep_summaries(std::vector<SweepRun>& runs, const std::string& what) {
  for (auto& j : runs) {
    if (j.summary) continue;
    const std::string sp = join_path(j.out_dir, "summary.json");
    std::error_code ec;
    if (!std::filesystem::exists(std::filesystem::symlink_status(sp, ec))) {
      if (!j.launched)
        throw InputError(j.out_dir + ": " + what + " run " + j.name + " has no summary.json: it has not been run (or its folder was cleared); " +
                         "run the command without --report-only to run it");
      throw RunError(what + " run " + j.name + " wrote no summary.json (exit status " + std::to_string(j.status) + "; see " + j.out_dir + ".log)");
    }
    j.summary = read_summary(sp);  // the reader rule (io/input_file.h) is its own
  }
}

std::string sweep_interrupted_message(const std::string& program) {
  return program + ": interrupted; the stopped runs left checkpoints: the same command resumes them (finished runs are kept)";
}

}  // namespace millsim
