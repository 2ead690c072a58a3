#include "report/study_sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>

#include "io/input_file.h"
#include "observe/flights_csv.h"
#include "run/interrupt.h"
#include "scene/scene_loader.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim {

std::vector<SweepRun> plan_study(const StudyRequest& q, int jobs) {
  std::vector<SweepRun> list;
  for (const auto& path : q.scene_paths) {
    // Every study run tracks, profiles, maps its shell impacts (the vibration peak the paper's sensor would
    // see) and records its collision spectrum (Fig. 12); frames every second (no VTK) give Fig. 5 a common
    // drum angle.
    std::vector<std::string> sets = {"outputs.tracker=true",           "outputs.profile=true",     "outputs.shell_impacts=true",
                                     "outputs.collision_spectrum=true", "outputs.frames_every_s=1.0", "outputs.vtk=false"};
    for (const auto& v : sweep_vibration_sets(q.engine)) sets.push_back(v);  // the DEM's runs: the elastic shell
    sets.insert(sets.end(), q.sets.begin(), q.sets.end());
    sets.push_back("engine.kind=" + q.engine);
    for (const auto& t : sweep_thread_sets(q.engine, jobs)) sets.push_back(t);
    const Scene probe = load_scene(path, sets);
    if (q.fidelity != "full" && probe.coal.present) sets.push_back("charge.coal.radius_m=" + std::to_string(kDefaultCoalRadius));
    if (q.fidelity == "resolved") sets.push_back("run.duration_s=" + std::to_string(probe.run.startup_s + kResolvedWindow));
    SweepRun j = make_sweep_run("", path, sets, "");
    j.name = j.scene.name;
    j.out_dir = join_path(join_path(q.dir, "runs"), j.name);
    for (const auto& other : list)
      if (other.name == j.name) throw InputError(path + ": two study scenes are named '" + j.name + "'; allowed: distinct file names");
    list.push_back(std::move(j));  // launched by expected work, particles x simulated time: the 15 % run first
  }
  return list;
}

StudyCase study_case(const SweepRun& j, const std::string& dir) {
  StudyCase c;
  c.scene = j.scene;
  c.run_dir = "runs/" + j.name;
  c.summary = *j.summary;
  c.fill_pct = j.scene.coal.present ? 100 * j.scene.coal.fill_fraction : 0.0;
  c.theory = theory_at_fill(j.scene, c.fill_pct / 100, CosAlphaRounding::Exact);
  c.wall_s = run_wall_s(j);  // a kept or resumed run's cost is what its summary says (all its segments)
  // flights.csv, read once: ball C's first flight, and theta_B's batch means over blocks of detachment
  // time up to one median flight before the end (a ball that leaves the shell later has no landing in the
  // run, and the last block would be short of landings by construction).
  const std::string flights_path = join_path(dir, c.run_dir + "/flights.csv");
  const bool have_flights = is_input_file(flights_path);
  const std::vector<FlightRow> flights = have_flights ? read_flights_csv(flights_path) : std::vector<FlightRow>{};
  c.ball_c_flight = first_flight(flights, int(c.summary.count("ball_C", -1)), j.scene.run.startup_s);
  const double flight_s = c.summary.has("flight_time_median_s") ? c.summary.number("flight_time_median_s") : 0.0;
  std::vector<Flight> window;
  for (const FlightRow& r : flights)
    if (r.in_window) window.push_back(r.flight);
  c.landings = split_landings(window);
  if (have_flights)
    c.theta_b_blocks =
        theta_b_block_median(flights, j.scene.run.startup_s, j.scene.run.duration_s - (std::isfinite(flight_s) ? flight_s : 0.0), kStudyBlocks);
  return c;
}

namespace {

/// Throws InputError unless `path` is a regular file one of whose first three lines starts with `column`
/// (a CSV's header line: a table gnuplot reads by its column names).
void require_csv(const std::string& path, const std::string& what, const std::string& column) {
  std::ifstream in = open_input_file(path, kMaxTableFileBytes, "the " + what + " table of a run of millsim");
  std::string line;
  for (int k = 0; k < 3 && std::getline(in, line); ++k)
    if (line.rfind(column + ",", 0) == 0) return;
  throw InputError(path + ": no header line starting with '" + column + ",' (the " + what + " is cut or not millsim's)");
}

/// Why a run is no data point ("" when it finished).
std::string unfinished_reason(const SweepRun& j) {
  const Measurements& m = *j.summary;
  if (!m.flag("partial") && !m.flag("failed") && j.status == 0) return "";
  if (m.flag("failed")) return "stopped by a health check: " + m.text("failure");
  if (m.flag("interrupted")) return "interrupted (" + m.text("signal") + ")";
  if (j.status != 0) return "exit status " + std::to_string(j.status);
  return "partial (its summary.json)";
}

}  // namespace

void check_study_files(const std::string& dir, const Scene& scene, const Measurements&) {
  if (scene.outputs.tracker) {
    const std::string flights = join_path(dir, "flights.csv");
    require_csv(flights, "flights.csv", "particle");
    read_flights_csv(flights);  // the report reads every row
    require_csv(join_path(dir, "ball_C.csv"), "ball_C.csv", "t_s");
  }
  if (scene.outputs.collision_spectrum) require_csv(join_path(dir, "collision_spectrum.csv"), "collision_spectrum.csv", "pair_type");
}

int run_study(const StudyRequest& q, const RunLauncher& launch) {
  if (q.fidelity != "default" && q.fidelity != "full" && q.fidelity != "resolved")
    throw InputError("--fidelity: '" + q.fidelity + "' is not allowed; allowed: default, full, resolved");
  SweepOptions so = q.sweep;
  so.jobs = std::min<int>(so.jobs, int(q.scene_paths.size()));
  so.kept_files = check_study_files;
  // Load and validate every scene with its overrides before anything is written.
  std::vector<SweepRun> list = plan_study(q, so.jobs);
  make_output_dir(q.dir);
  make_output_dir(join_path(q.dir, "runs"));
  if (!so.quiet)
    std::cerr << "millsim study: " << list.size() << " scenes, engine " << q.engine << ", fidelity " << q.fidelity << ", " << so.jobs
              << " in parallel -> " << q.dir << std::endl;
  const auto t0 = std::chrono::steady_clock::now();
  if (q.report_only) {
    for (auto& j : list) j.status = 0;
  } else if (!run_sweep(list, so, launch)) {
    // Each fill level's runs started from its settled bed (unless --own-beds), kept in DIR/beds.
    std::cerr << sweep_interrupted_message("millsim study") << std::endl;
    return interrupted_exit_status();
  }
  // The summaries are read back (with --report-only, whatever the folder holds); a run that did not
  // finish is no data point: named, and left out of everything below.
  read_sweep_summaries(list, "study");
  std::vector<StudyCase> cases;
  StudySettings st;
  for (const auto& j : list) {
    const std::string why = unfinished_reason(j);
    if (why.empty() && q.report_only) try {  // the stored files the report reads, before anything is written
        check_study_files(j.out_dir, j.scene, *j.summary);
      } catch (const InputError& e) {
        throw InputError(j.out_dir + ": study run " + j.name + ": " + e.what() + "; run the study without --report-only to run it again");
      }
    if (why.empty()) cases.push_back(study_case(j, q.dir));
    else st.excluded.push_back(j.name + " (runs/" + j.name + "): " + why);
  }
  for (const auto& e : st.excluded) std::cerr << "millsim study: left out of every table, fit and figure (the run did not finish): " << e << std::endl;
  st.engine = q.engine;
  st.fidelity = q.fidelity;
  st.overrides = list.front().sets;
  st.jobs = so.jobs;
  if (!q.report_only)
    for (const auto& j : list) {
      if (j.reuse == RunReuse::Keep) ++st.kept;
      else if (j.reuse == RunReuse::Resume) ++st.resumed;
    }
  st.wall_s = q.report_only ? 0.0 : std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::sort(cases.begin(), cases.end(), [](const StudyCase& a, const StudyCase& b) { return a.fill_pct < b.fill_pct; });
  if (q.figures) q.figures(q.dir, cases, q.engine);
  const std::vector<std::string> verdicts = write_study_report(q.dir, cases, st);
  if (q.report_only)
    std::cout << "millsim study: report rewritten from the " << list.size() << " stored runs; wrote " << join_path(q.dir, "report.md") << "\n";
  else
    std::cout << "millsim study: " << list.size() << " runs in " << int(st.wall_s) << " s; wrote " << join_path(q.dir, "report.md") << "\n";
  for (const auto& v : verdicts) std::cout << "  " << v << "\n";
  if (st.excluded.empty()) return 0;
  std::cerr << "millsim study: " << st.excluded.size() << " of " << list.size() << " runs did not finish; report.md names them and rests on the others only (exit status "
            << kExitRun << ")" << std::endl;
  return kExitRun;
}

}  // namespace millsim
