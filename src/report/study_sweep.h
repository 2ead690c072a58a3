// StudySweep: the paper study as a sweep: its fill levels (scenes/paper/fill{0,5,10,15}.toml by default), each
// run with the study's outputs at the chosen fidelity, then read back into the study's cases and written
// up (report/study_report.h). `millsim study` is its command line.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "report/study_report.h"
#include "run/sweep.h"

namespace millsim {

/// The default study's coal resolution: 20 mm spheres hold the paper's fill level (the same bulk volume)
/// with 8x fewer particles than 10 mm ones, which keeps the four fill levels short to run (their wall time:
/// docs/study.md, "The default study"). m
inline constexpr double kDefaultCoalRadius = 0.02;

/// The resolved study's statistics window: 18x the default study's 4 s. The standard error of the theta_B
/// slope falls as 1/sqrt(flights), so the first version's window (24 s) needed (its slope error / the 0.1 deg
/// per % aimed at)^2 times the flights, and 3 times (72 s) leave a margin for the next realisation's scatter.
/// The errors both versions gave, by the IQR and by batch means (which allow for a charge that drifts):
/// docs/study.md, "The resolved study" (report.md's "What resolving the trend takes" recomputes the factor
/// from each study's own runs). s
inline constexpr double kResolvedWindow = 72.0;

/// Writes figures the library cannot draw (Fig. 5 needs the renderer) from the finished cases: (dir, cases, engine).
using StudyFigures = std::function<void(const std::string&, const std::vector<StudyCase>&, const std::string&)>;

/// What a study is run with.
struct StudyRequest {
  std::vector<std::string> scene_paths;  ///< the fill levels' scene files, resolved
  std::string dir;                       ///< the study directory; the runs go to DIR/runs/<scene name>
  std::string engine = "bullet";         ///< engine name
  std::string fidelity = "default";      ///< default, full or resolved (InputError otherwise)
  std::vector<std::string> sets;         ///< --set overrides for every scene
  SweepOptions sweep;                    ///< jobs (capped at the scene count), quiet, restart, shared beds
  bool report_only = false;              ///< run nothing: rewrite the report from DIR/runs
  StudyFigures figures;                  ///< called before the report is written (may be empty)
};

/// The study's runs: each scene with the study's outputs, `q.sets`, the engine and the fidelity's coal
/// radius and window, loaded and validated; `jobs` is the number at once (a DEM run's threads share the cores).
std::vector<SweepRun> plan_study(const StudyRequest& q, int jobs);

/// A finished run read back as a study case (its summary, theory, ball C's flight, theta_B's batch means).
StudyCase study_case(const SweepRun& run, const std::string& dir);

/// The files of a finished study run its report reads, checked before the run is kept (SweepOptions::
/// kept_files) and before --report-only writes anything: flights.csv and ball_C.csv (outputs.tracker),
/// collision_spectrum.csv (outputs.collision_spectrum), each a regular file with its header line.
void check_study_files(const std::string& dir, const Scene& scene, const Measurements& summary);

/// Runs the study (or, with report_only, reads the stored runs), writes its report and prints the verdict.
/// Returns the exit status: 0, kExitRun when a run did not finish, kExitInterrupted when interrupted.
int run_study(const StudyRequest& q, const RunLauncher& launch = child_process_launcher());

}  // namespace millsim
