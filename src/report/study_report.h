// The paper study's tables, figures and report, from the runs of its fill levels.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "observe/flight_tracker.h"
#include "observe/landing_classes.h"
#include "observe/measurements.h"
#include "report/block_median.h"
#include "scene/scene.h"
#include "theory/theory.h"
#include "util/stats.h"

namespace millsim {

/// One fill level of the study: its scene, the run's directory (relative to the study directory) and
/// summary, and the theory at its fill.
struct StudyCase {
  Scene scene;
  std::string run_dir;   ///< relative to the study directory, e.g. "runs/fill15"
  Measurements summary;  ///< the run's measurements (summary.json)
  double fill_pct = 0;   ///< the scene's fill level (0 without coal). %
  TheoryPoint theory;    ///< exact theory at this fill
  double wall_s = 0;     ///< wall time of the run. s
  /// Ball C's first flight after start-up, from flights.csv (empty when it made none).
  std::optional<Flight> ball_c_flight;
  /// theta_B's batch means over kStudyBlocks time blocks of the statistics window (from flights.csv; not
  /// ok when a block has too few landings or the file is absent).
  BlockMedian theta_b_blocks;
  /// The statistics window's landings by class (toe side, past C, rising side) and the detachment
  /// distribution, from flights.csv (empty when the file is absent).
  LandingSplit landings;
};

/// Time blocks per run for theta_B's batch-means error.
constexpr int kStudyBlocks = 6;

/// The weighted line of theta_B against fill from the runs' batch means (block means, block errors); not ok
/// unless two cases or more have them.
LinearFit theta_b_block_fit(const std::vector<StudyCase>& cases);

/// What the study was run with, for the report.
struct StudySettings {
  std::string engine;
  std::string fidelity;                ///< "default" or "full"
  std::vector<std::string> overrides;  ///< the --set overrides applied to every scene
  double wall_s = 0;                   ///< wall time of the whole study (0 = not known: report rewritten from stored runs). s
  int jobs = 1;                        ///< runs in parallel
  int kept = 0;                        ///< runs kept from an earlier invocation (finished there; not run again)
  int resumed = 0;                     ///< runs this invocation resumed from a checkpoint
  /// Runs left out of every table, fit and figure because they did not finish (stopped by a health check,
  /// interrupted or failed), one line each: "fill10: stopped by a health check at t = 1.91 s: ...".
  std::vector<std::string> excluded;
};

/// Writes table1_theory.csv, table2_detachment.csv, table3_power.csv, table4_dem.csv, the figures
/// fig3, fig6-fig11 and report.md into `dir`, from the finished runs `cases` (settings.excluded names the
/// others at the head of report.md; with no finished run, report.md says only that). Returns the report's
/// verdict lines.
std::vector<std::string> write_study_report(const std::string& dir, std::vector<StudyCase>& cases, const StudySettings& settings);

/// Reads ball C's first flight whose detachment lies at or after `t_from` from a flights.csv (none when
/// the file is absent or holds no such flight; a malformed file is an InputError). `ball` is ball C's index.
std::optional<Flight> read_first_flight(const std::string& flights_csv, int ball, double t_from);
/// The same from rows already read.
std::optional<Flight> first_flight(const std::vector<FlightRow>& rows, int ball, double t_from);

/// A summary number as the study compares and fits it: a shell angle (key theta_*_deg) on the tracker's
/// branch [90, 450) (shell_theta_unwrapped_deg), so a median 7 deg past C reads 367, beside 340 at a lower
/// fill, not 7; any other number as stored.
double study_number(const StudyCase& c, const std::string& key);

/// The weighted least-squares line of the median theta_B against the fill level (weights 1 / se^2), and
/// the theory's slope over the same fills (deg per %; NaN for fewer than two cases).
LinearFit theta_b_fit(const std::vector<StudyCase>& cases);
/// The same for the toe-side landings' median theta_B (the paper's B: landings before C), from each case's
/// LandingSplit; not ok unless every case has toe-side landings.
LinearFit theta_b_toe_fit(const std::vector<StudyCase>& cases);
/// A fitted slope in words, its error with lack of fit first: "+0.91 ± 0.42 (± 0.08 from the points' own
/// errors alone; chi2/dof 28.0)", with `digits` decimals.
std::string slope_with_errors(const LinearFit& f, int digits = 2);
/// The same for any summary number with a standard error (key: a summary.json measurement, taken by
/// study_number); not ok when a case lacks it or its error.
LinearFit fill_fit(const std::vector<StudyCase>& cases, const std::string& key);
double theory_theta_slope(const std::vector<StudyCase>& cases);

}  // namespace millsim
