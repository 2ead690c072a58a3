// ConvergenceSweep: the convergence study (run/convergence.h) as a sweep: every accuracy setting of each
// engine on one scene, run one after the other in this process (so each wall time is measured alone), each
// in its own folder DIR/runs/<engine>_<knob>_<value> so that an interrupted sweep resumes where it stopped.
// `millsim convergence` is its command line.
#pragma once

#include <string>
#include <vector>

#include "run/convergence.h"
#include "run/sweep.h"

namespace millsim {

/// What a convergence sweep is run with.
struct ConvergenceRequest {
  std::string scene_path;          ///< the scene
  std::string dir;                 ///< output directory
  std::vector<EngineKind> engines;  ///< the engines swept
  std::string reference_engine;    ///< judge every engine against this one's reference ("": each its own)
  double duration_s = 0;           ///< rotation time of every run (0: the scene's). s
  bool quick = false;              ///< two values per knob and a coarser reference (tests)
  std::vector<std::string> sets;   ///< --set overrides for every run
  SweepOptions sweep;              ///< quiet, restart, shared beds (jobs: one at a time)
};

/// The sweep's settings and their runs (scenes loaded and checked against the engine), in order.
std::vector<std::pair<ConvergenceSetting, SweepRun>> plan_convergence(const ConvergenceRequest& q);

/// Runs the sweep, writes its outputs and prints the report. Returns 0, or the interrupted exit status
/// (130, 143) when a run was interrupted (it left a checkpoint; the same command resumes it).
int run_convergence(const ConvergenceRequest& q, const RunLauncher& launch = in_process_launcher());

}  // namespace millsim
