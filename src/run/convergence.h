// Convergence: error against run time. For each engine a sweep of its accuracy knobs (Bullet: time step
// and solver iterations; DEM: time step as a fraction of the contact time, and the contact time, which
// sets the stiffness), each run measured on the paper's observables and compared with a reference run of
// the same engine. The reference is the finest setting of every knob together; it is shown converged by
// comparing it with the run one notch coarser in every knob (`reference_check`).
#pragma once

#include <string>
#include <vector>

#include "observe/measurements.h"
#include "run/equivalence.h"
#include "scene/scene.h"

namespace millsim {

/// One run of a sweep.
struct ConvergenceSetting {
  std::string engine;             ///< "bullet" or "dem"
  std::string knob;               ///< "dt_s", "solver_iterations", "dt_fraction", "stiffness_scale", or "reference"/"reference_check"
  double value = 0;               ///< the knob's value (in its unit; for reference rows the time step). s or 1
  std::vector<std::string> sets;  ///< scene overrides that make the setting
  bool is_default = false;        ///< the engine's default value of this knob
};

/// The sweeps for one engine. `quick` keeps two values per knob (for tests).
std::vector<ConvergenceSetting> convergence_settings(EngineKind engine, bool quick, const Scene& base);
/// The overrides that multiply the DEM stiffness of scene `s` by `scale`: its three materials' moduli (stiffness
/// = "modulus", and Hertz-Mindlin), its contact time by 1/sqrt(scale) ("contact_time") or its stiffness_N_m
/// ("constant"). Every contact then lasts 1/sqrt(scale) as long (Hertz-Mindlin: scale^(-2/5)).
std::vector<std::string> stiffness_scale_sets(const Scene& s, double scale);

/// The observables compared, with the unit their error is given in.
struct ConvergenceMetric {
  const char* key;   ///< the measurement (measurement_catalogue.h)
  bool relative;     ///< error as a fraction of the reference (power, speed) or absolute (angles, deg)
  double tolerance;  ///< acceptance: 0.05 for power, 3 deg for angles; <= 0 = reported, not judged
};
const std::vector<ConvergenceMetric>& convergence_metrics();

/// One measured run.
struct ConvergenceRun {
  ConvergenceSetting setting;
  Measurements summary;  ///< the run's measurements (summary.json)
  double wall_s = 0;     ///< wall time of the run. s
};

/// One row of error_vs_runtime.csv.
struct ConvergenceError {
  std::string engine, knob;
  double value = 0, wall_s = 0;
  std::string metric;
  double measured = 0;  ///< the run's value
  double error = 0;     ///< |measured - reference| (relative for power and speed)
  double noise = 0;     ///< combined sampling error of run and reference, in the error's unit (NaN if unknown; 0 for the reference itself)
  /// The error judged against the metric's tolerance with its noise (run/equivalence.h); Info for a metric
  /// reported, not judged.
  Equivalence judged;
};

/// Errors of every run against its engine's reference (the run with knob "reference"), or, when
/// reference_engine is set, against that engine's reference (an engine whose own finest setting is not
/// converged is judged against one that is: Bullet against the spring-dashpot engine).
std::vector<ConvergenceError> convergence_errors(const std::vector<ConvergenceRun>& runs, const std::string& reference_engine = "");

/// A run's verdict over its judged metrics (overall_verdict): Pass when every one's 95 % interval lies
/// within the acceptance, Fail when one lies beyond it, NotResolved when none fails but one straddles it.
Verdict convergence_verdict(const std::vector<ConvergenceError>& errors, const std::string& engine, const std::string& knob, double value);

/// Whether a run meets the acceptance (power within 5 %, angles within 3 deg of the reference), resolved:
/// its convergence_verdict is Pass.
bool meets_tolerance(const std::vector<ConvergenceError>& errors, const std::string& engine, const std::string& knob, double value);

/// Indices of the runs of `engine` on the Pareto front of (wall time, worst normalised error): no other
/// run of that engine is both faster and more accurate. The normalised error of a run is the largest of
/// error / tolerance over the judged metrics.
std::vector<size_t> pareto_front(const std::vector<ConvergenceRun>& runs, const std::vector<ConvergenceError>& errors, const std::string& engine);

/// Worst normalised error of a run (see pareto_front); NaN when a metric is missing.
double normalised_error(const std::vector<ConvergenceError>& errors, const std::string& engine, const std::string& knob, double value);

/// Writes error_vs_runtime.csv, runs.csv, error_vs_runtime.png (if gnuplot is present) and report.md into
/// `dir`. Returns the report's text.
std::string write_convergence_outputs(const std::string& dir, const std::string& scene_name, const std::vector<ConvergenceRun>& runs,
                                      const std::string& reference_engine = "");

}  // namespace millsim
