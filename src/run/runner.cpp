#include "run/runner.h"

#include "charge/psd_csv.h"
#include "run/live_run.h"
#include "run/run_manifest.h"
#include "util/output.h"

namespace millsim {

RunOutcome run_scene(const Scene& scene, const RunOptions& opt) {
  // Everything that can refuse the input, before the output directory exists.
  RunPlan plan(scene, opt);
  if (!opt.out_dir.empty()) make_output_dir(opt.out_dir);
  // Begin or resume, step to the end or until stopped, and leave a checkpoint when stopped early.
  LiveRun run(plan);
  RunOutcome out;
  run.advance(out);
  run.leave_checkpoint(out);
  // What was measured, and the record of how.
  summarise_run(plan, run, out);
  if (!opt.out_dir.empty()) {
    write_file_atomic(join_path(opt.out_dir, "manifest.json"), run_manifest(plan, run).dump(2) + "\n");
    write_psd_csv(join_path(opt.out_dir, "psd.csv"), plan.charge.report);
    write_file_atomic(join_path(opt.out_dir, "summary.json"), out.summary.to_json().dump(2) + "\n");
  }
  return out;
}

}  // namespace millsim
