#include "run/crosscheck_sweep.h"

#include <filesystem>
#include <iostream>
#include <memory>

#include "charge/charge.h"
#include "engine/engine.h"
#include "util/error.h"
#include "util/format.h"
#include "util/output.h"

namespace millsim {
namespace {

/// "crosscheck: ENGINE ..." as each run starts; the run's own progress line follows.
class CrosscheckProgress final : public SweepProgress {
 public:
  void started(const SweepRun& run, const std::string&) override { std::cerr << "crosscheck: " << run.name << " ..." << std::endl; }
  void ended(const SweepRun&, bool, const std::string&) override {}
};

/// Runs both engines into their directories (cleared first when `clear`: a longer round replaces a shorter
/// one's files) and reads their summaries. A run stopped by a health check or interrupted is a RunError.
void run_both(std::vector<SweepRun>& runs, const SweepOptions& o, const RunLauncher& launch, bool clear) {
  if (clear)
    for (const auto& j : runs) {
      std::error_code ec;
      std::filesystem::remove_all(j.out_dir, ec);
    }
  run_sweep(runs, o, launch);
  for (const auto& j : runs) {
    if (j.status == -1 && !j.launched) continue;
    if (j.summary && j.summary->flag("failed"))
      throw RunError("crosscheck: the " + j.name + " run was stopped by a health check: " + j.summary->text("failure"));
    if (j.status != 0) throw RunError("crosscheck: interrupted during the " + j.name + " run; no crosscheck.csv written");
  }
  read_sweep_summaries(runs, "crosscheck");
}

/// The metrics not resolved, comma-separated.
std::string unresolved_names(const std::vector<CrosscheckRow>& rows) {
  std::string t;
  for (const auto& r : rows)
    if (r.judged.verdict == Verdict::NotResolved) t += (t.empty() ? "" : ", ") + r.metric;
  return t;
}

}  // namespace

std::vector<SweepRun> plan_crosscheck(const CrosscheckRequest& q, double duration_s) {
  std::vector<std::string> sets = q.sets;
  sets.push_back("outputs.tracker=true");
  sets.push_back("outputs.profile=true");
  if (duration_s > 0) sets.push_back("run.duration_s=" + format_number("%.9g", duration_s));
  std::vector<SweepRun> runs;
  for (const char* kind : {"bullet", "dem"}) {
    std::vector<std::string> s = sets;
    s.push_back(std::string("engine.kind=") + kind);
    runs.push_back(make_sweep_run(kind, q.scene_path, s, join_path(q.dir, kind)));
    runs.back().cost = 0;  // Bullet first
    check_engine(runs.back().scene, build_charge(runs.back().scene));
  }
  return runs;
}

double crosscheck_max_duration_s(const CrosscheckRequest& q, const Scene& scene) {
  const double d = scene.run.duration_s;
  if (q.max_duration_s != 0 && !q.extend) throw InputError("--max-duration: only with --extend-until-resolved");
  if (q.max_duration_s == 0) return 4 * d;
  if (!(q.max_duration_s >= d))
    throw InputError("--max-duration: " + format_number("%g", q.max_duration_s) + " s is shorter than the scene's run.duration_s (" +
                     format_number("%g", d) + " s); allowed: >= run.duration_s, or 0 for 4 x it");
  return q.max_duration_s;
}

int run_crosscheck(const CrosscheckRequest& q, const RunLauncher& launch) {
  std::vector<SweepRun> runs = plan_crosscheck(q);
  const double cap_s = crosscheck_max_duration_s(q, runs.front().scene);
  make_output_dir(q.dir);
  install_interrupt_handler();
  // Both engines start from one settled bed (unless --own-beds): the comparison is then of the rotating
  // charge alone, and the settling is paid once. Every run starts afresh; the first to fail stops it.
  SweepOptions o = q.sweep;
  o.jobs = 1;
  o.reuse = false;
  o.stop_on_failure = true;
  o.progress = std::make_shared<CrosscheckProgress>();
  run_both(runs, o, launch, false);
  auto rows = compare_summaries(*runs[0].summary, *runs[1].summary);
  // Longer runs while a metric is not resolved: both again from the same bed and seed, for as long as the
  // widest interval needs if its difference stays (extended_duration_s), up to the cap.
  while (q.extend && crosscheck_unresolved(rows) > 0) {
    const RunSpec& now = runs.front().scene.run;
    const double next_s = extended_duration_s(rows, now.startup_s, now.duration_s, cap_s);
    if (!(next_s > now.duration_s)) break;
    std::cout << "crosscheck: not resolved at run.duration_s = " << format_number("%g", now.duration_s) << " s: " << unresolved_names(rows)
              << "; both engines again to " << format_number("%g", next_s) << " s (at most " << format_number("%g", cap_s) << " s)" << std::endl;
    runs = plan_crosscheck(q, next_s);
    run_both(runs, o, launch, true);
    rows = compare_summaries(*runs[0].summary, *runs[1].summary);
  }
  const Measurements &b = *runs[0].summary, &d = *runs[1].summary;
  write_file_atomic(join_path(q.dir, "crosscheck.csv"), crosscheck_csv(rows));
  std::cout << "millsim crosscheck: " << runs[0].scene.name << " (" << b.count("balls") << " balls, " << b.count("coal") << " coal; "
            << runs[0].scene.run.duration_s << " s of rotation; dt bullet " << b.number("dt_s") << " s, dem " << d.number("dt_s") << " s)\n"
            << crosscheck_table(rows);
  const int failed = crosscheck_failures(rows), unresolved = crosscheck_unresolved(rows);
  std::cout << "wrote " << join_path(q.dir, "crosscheck.csv") << "; " << failed << " metric(s) outside tolerance, " << unresolved << " not resolved";
  if (unresolved && q.extend) std::cout << " (at the cap, run.duration_s = " << format_number("%g", runs[0].scene.run.duration_s) << " s)";
  std::cout << "\n";
  return failed ? kExitRun : (unresolved ? kExitNotResolved : 0);
}

int run_crosscheck(const CrosscheckRequest& q) {
  RunOptions base;
  base.progress = q.progress;
  base.command_line = q.command_line;
  return run_crosscheck(q, in_process_launcher(base));
}

}  // namespace millsim
