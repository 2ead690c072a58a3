#include "run/crosscheck_sweep.h"

#include <iostream>
#include <memory>

#include "charge/charge.h"
#include "engine/engine.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim {
namespace {

/// "crosscheck: ENGINE ..." as each run starts; the run's own progress line follows.
class CrosscheckProgress final : public SweepProgress {
 public:
  void started(const SweepRun& run, const std::string&) override { std::cerr << "crosscheck: " << run.name << " ..." << std::endl; }
  void ended(const SweepRun&, bool, const std::string&) override {}
};

}  // namespace

std::vector<SweepRun> plan_crosscheck(const CrosscheckRequest& q) {
  std::vector<std::string> sets = q.sets;
  sets.push_back("outputs.tracker=true");
  sets.push_back("outputs.profile=true");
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

int run_crosscheck(const CrosscheckRequest& q, const RunLauncher& launch) {
  std::vector<SweepRun> runs = plan_crosscheck(q);
  make_output_dir(q.dir);
  install_interrupt_handler();
  // Both engines start from one settled bed (unless --own-beds): the comparison is then of the rotating
  // charge alone, and the settling is paid once. Every run starts afresh; the first to fail stops it.
  SweepOptions o = q.sweep;
  o.jobs = 1;
  o.reuse = false;
  o.stop_on_failure = true;
  o.progress = std::make_shared<CrosscheckProgress>();
  run_sweep(runs, o, launch);
  for (const auto& j : runs) {
    if (j.status == -1 && !j.launched) continue;
    if (j.summary && j.summary->flag("failed"))
      throw RunError("crosscheck: the " + j.name + " run was stopped by a health check: " + j.summary->text("failure"));
    if (j.status != 0) throw RunError("crosscheck: interrupted during the " + j.name + " run; no crosscheck.csv written");
  }
  read_sweep_summaries(runs, "crosscheck");
  const Measurements &b = *runs[0].summary, &d = *runs[1].summary;
  const auto rows = compare_summaries(b, d);
  write_file_atomic(join_path(q.dir, "crosscheck.csv"), crosscheck_csv(rows));
  std::cout << "millsim crosscheck: " << runs[0].scene.name << " (" << b.count("balls") << " balls, " << b.count("coal") << " coal; dt bullet "
            << b.number("dt_s") << " s, dem " << d.number("dt_s") << " s)\n"
            << crosscheck_table(rows);
  const int failed = crosscheck_failures(rows);
  std::cout << "wrote " << join_path(q.dir, "crosscheck.csv") << "; " << failed << " metric(s) outside tolerance\n";
  return failed ? kExitRun : 0;
}

int run_crosscheck(const CrosscheckRequest& q) {
  RunOptions base;
  base.progress = q.progress;
  base.command_line = q.command_line;
  return run_crosscheck(q, in_process_launcher(base));
}

}  // namespace millsim
