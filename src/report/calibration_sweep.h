// CalibrationSweep: the runs of the fill-level meter (`millsim calibrate`): one mill at each fill level,
// optionally again with a 30 t and a 45 t ball load and a wet coal (the robustness variants), and held-out
// fill levels to estimate back; read back into calibration runs and written up (report/calibration_report.h).
#pragma once

#include <string>
#include <vector>

#include "report/calibration_report.h"
#include "run/sweep.h"

namespace millsim {

/// The robustness variants: the paper's claim is that theta does not depend on the ball load or on the
/// coal's moisture (here: a wet coal's higher friction and lower restitution). The ball loads are the
/// scene's times 30/38 and 45/38: 30 t and 45 t for the paper's 38 t mill.
std::vector<CalibrationVariant> robustness_variants(const Scene& scene);

/// What a calibration is run with.
struct CalibrationRequest {
  std::string scene_path;            ///< the mill and ball load (its coal, if any, sets the coal's properties)
  std::string dir;                   ///< the calibration directory; runs in DIR/runs
  std::string engine = "bullet";     ///< engine name
  std::vector<double> fills;         ///< fill levels of the calibration (two or more). %
  std::vector<double> holdout;       ///< fill levels estimated back, not fitted. %
  bool robustness = false;           ///< also the robustness variants
  double coal_radius_m = 0.02;       ///< coal sphere radius (0: the scene's). m
  std::vector<std::string> sets;     ///< --set overrides for every run
  SweepOptions sweep;                ///< jobs, quiet, restart, shared beds
  bool report_only = false;          ///< run nothing: rewrite the outputs from DIR/runs
};

/// One planned run: what the report needs of it, and the run.
struct CalibrationPlanItem {
  CalibrationRun run;  ///< variant, fill, hold-out, theory and run_dir (relative to DIR)
  SweepRun sweep;
};

/// Every run of the calibration (variants x fills, then the hold-outs of the baseline), loaded and validated.
std::vector<CalibrationPlanItem> plan_calibration(const CalibrationRequest& q, const std::vector<CalibrationVariant>& variants);

/// Runs the calibration (or reads the stored runs), writes its outputs and prints the verdict. Returns
/// 0, kExitRun when a run failed or was stopped by a health check, kExitInterrupted when interrupted.
int run_calibration(const CalibrationRequest& q, const RunLauncher& launch = child_process_launcher());

}  // namespace millsim
