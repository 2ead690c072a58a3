// millsim study [SCENES...] --out DIR [--engine bullet|dem] [--fidelity default|full|resolved] [--set k=v ...]
// Runs the paper's fill levels (in parallel processes), then writes the paper's tables, figures and report.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "app/child_runs.h"
#include "app/cli_util.h"
#include "app/commands.h"
#include "io/json_input.h"
#include "report/study_report.h"
#include "scene/scene_loader.h"
#include "util/error.h"
#include "util/format.h"
#include "util/output.h"

#ifdef MILLSIM_HAVE_RENDER
#include "engine/drum_geometry.h"
#include "io/frame_file.h"
#include "render/frame_renderer.h"
#include "render/image.h"
#include "render/render_options.h"
#endif

namespace fs = std::filesystem;

namespace millsim::app {
namespace {

/// The default study's coal resolution: 20 mm spheres hold the paper's fill level (the same bulk volume)
/// with 8x fewer particles than 10 mm ones, which keeps the four fill levels short to run (their wall time:
/// docs/study.md, "The default study").
constexpr double kDefaultCoalRadius = 0.02;

/// The resolved study's statistics window: 18x the default study's 4 s. The standard error of the theta_B
/// slope falls as 1/sqrt(flights), so the first version's window (24 s) needed (its slope error / the 0.1 deg
/// per % aimed at)^2 times the flights, and 3 times (72 s) leave a margin for the next realisation's scatter.
/// The errors both versions gave, by the IQR and by batch means (which allow for a charge that drifts):
/// docs/study.md, "The resolved study" (report.md's "What resolving the trend takes" recomputes the factor
/// from each study's own runs).
constexpr double kResolvedWindow = 72.0;

/// Fig. 5: the last stored frame of every fill level, rendered and placed in a 2 x 2 grid, each panel with
/// its caption (fill, engine, time, the simulated and theoretical theta_B), a species key, a scale bar and
/// the drum's direction of rotation. The runs write frames on the same simulated-time clock and their
/// drums turn alike, so the frames share a drum angle.
void write_fig5(const std::string& dir, const std::vector<StudyCase>& cases, const std::string& engine) {
#ifdef MILLSIM_HAVE_RENDER
  // The latest frame time that every run has, so that all panels show the same drum angle.
  std::vector<std::vector<std::pair<double, std::string>>> frames(cases.size());
  double common = 1e300;
  for (size_t k = 0; k < cases.size(); ++k) {
    const fs::path fdir = join_path(join_path(dir, cases[k].run_dir), "frames");
    if (!fs::is_directory(fdir)) return;
    double latest = -1e300;
    for (const auto& e : fs::directory_iterator(fdir))
      if (e.path().extension() == ".msf") {
        const double t = read_frame_binary(e.path().string()).frame.time_s;
        frames[k].emplace_back(t, e.path().string());
        latest = std::max(latest, t);
      }
    common = std::min(common, latest);
  }
  std::vector<render::Image> panels;
  render::FrameRenderer renderer(960, 720);
  for (size_t k = 0; k < cases.size(); ++k) {
    std::string best;
    double best_dt = 1e300;
    for (const auto& [t, path] : frames[k])
      if (std::abs(t - common) < best_dt) best_dt = std::abs(t - common), best = path;
    if (best.empty()) continue;
    const StoredFrame sf = read_frame_binary(best);
    const StudyCase& c = cases[k];
    render::RenderOptions o;
    o.caption = "fill " + format_number("%g", c.fill_pct) + " % | " + engine + " | t = " + format_number("%.2f", sf.frame.time_s) + " s | θ_B " +
                format_number("%.1f", c.summary.number("theta_B_median_deg"), "-") + "° (theory " + format_number("%.1f", c.theory.theta_deg) + "°)";
    o.species_key = true;
    o.scale_bar_m = render::nice_scale_bar_m(c.scene.mill.radius_m);
    o.rotation_arrow = true;
    panels.push_back(renderer.render(sf.frame, make_drum_geometry(c.scene), o));
  }
  if (!panels.empty()) render::write_png(join_path(dir, "fig5_charge_motion.png"), render::tile_grid(panels, 2, 8));
#else
  (void)dir;
  (void)cases;
  (void)engine;
  std::cerr << "millsim study: fig5_charge_motion.png skipped: built without the renderer (install libosmesa6-dev, libpng-dev)\n";
#endif
}

}  // namespace

int cmd_study(int argc, char** argv) {
  cxxopts::Options opts(argv[0],
                        "The paper study: runs the fill levels (default: scenes/paper/fill{0,5,10,15}.toml) and writes\n"
                        "table1_theory.csv, table2_detachment.csv, table3_power.csv, table4_dem.csv, fig3, fig6-fig12 and\n"
                        "report.md into DIR. --fidelity default uses 20 mm coal (8x fewer particles than 10 mm);\n"
                        "full uses the scenes as written (10 mm coal, 4 s of rotation after start-up). Run times\n"
                        "and results of each fidelity: docs/study.md.");
  opts.add_options()("scenes", "scene files (default: the paper's four fill levels)", cxxopts::value<std::vector<std::string>>());
  add_out_option(opts, "output directory", "out/study");
  add_engine_option(opts, "engine: bullet or dem", "bullet");
  opts.add_options()("fidelity",
                     "default (20 mm coal, the scenes' times), full (the scenes as written) or resolved (20 mm coal, "
                     "72 s of statistics per fill level: the window sized for a theta_B slope error of 0.1 deg per %); "
                     "what each measured: docs/study.md",
                     cxxopts::value<std::string>()->default_value("default"))(
      "jobs", "runs in parallel (0 = one per core)", cxxopts::value<int>()->default_value("0"))(
      "report-only", "do not run: rewrite the tables, figures and report from the runs already in DIR/runs")(
      "own-beds", "every run settles its own charge (default: each scene's runs start from one bed settled by the DEM engine, kept in DIR/beds)")(
      "restart", "run every scene from the start (by default a run DIR/runs holds for the same scene is kept if finished, resumed if it left a checkpoint)");
  add_set_option(opts, "override a scene key in every scene, section.key=value (repeatable)");
  add_quiet_option(opts);
  opts.add_options()("h,help", "print this help");
  opts.parse_positional({"scenes"});
  opts.positional_help("[SCENES...]");
  auto r = parse_or_throw(opts, argc, argv);
  if (handle_help(opts, r)) return 0;

  const std::string engine = engine_kind_name(parse_engine(r["engine"].as<std::string>()));
  const std::string fidelity = r["fidelity"].as<std::string>();
  if (fidelity != "default" && fidelity != "full" && fidelity != "resolved")
    throw InputError("--fidelity: '" + fidelity + "' is not allowed; allowed: default, full, resolved");
  const std::string dir = out_arg(r, "millsim study");
  std::vector<std::string> scene_paths;
  if (r.count("scenes"))
    scene_paths = r["scenes"].as<std::vector<std::string>>();
  else
    for (int f : {0, 5, 10, 15}) scene_paths.push_back(scenes_dir() + "/paper/fill" + std::to_string(f) + ".toml");
  const std::vector<std::string> user_sets = set_args(r);
  const int jobs = std::min<int>(jobs_arg(r), int(scene_paths.size()));

  // Load and validate every scene with its overrides before anything is written.
  struct Job {
    std::string path, name;
    std::vector<std::string> sets;
    Scene scene;
    int status = -1;
    double wall_s = 0;
    RunReuse reuse = RunReuse::Start;
  };
  std::vector<Job> list;
  for (const auto& p : scene_paths) {
    Job j;
    j.path = resolve_scene_path(p);
    // Every study run tracks, profiles, maps its shell impacts (the vibration peak the paper's sensor would
    // see) and records its collision spectrum (Fig. 12); frames every second (no VTK) give Fig. 5 a common
    // drum angle.
    j.sets = {"outputs.tracker=true",           "outputs.profile=true",     "outputs.shell_impacts=true", "outputs.collision_spectrum=true",
              "outputs.frames_every_s=1.0", "outputs.vtk=false"};
    j.sets.insert(j.sets.end(), user_sets.begin(), user_sets.end());
    j.sets.push_back("engine.kind=" + engine);
    if (engine == "dem" && jobs > 1)
      j.sets.push_back("engine.dem.threads=" + std::to_string(std::max(1u, std::thread::hardware_concurrency()) / jobs));
    Scene probe = load_scene(j.path, j.sets);
    if (fidelity != "full" && probe.coal.present) j.sets.push_back("charge.coal.radius_m=" + std::to_string(kDefaultCoalRadius));
    if (fidelity == "resolved") j.sets.push_back("run.duration_s=" + std::to_string(probe.run.startup_s + kResolvedWindow));
    j.scene = load_scene(j.path, j.sets);
    j.name = j.scene.name;
    for (const auto& other : list)
      if (other.name == j.name) throw InputError(p + ": two study scenes are named '" + j.name + "'; allowed: distinct file names");
    list.push_back(std::move(j));
  }
  make_output_dir(dir);
  make_output_dir(join_path(dir, "runs"));

  if (!quiet(r))
    std::cerr << "millsim study: " << list.size() << " scenes, engine " << engine << ", fidelity " << fidelity << ", " << jobs << " in parallel -> "
              << dir << std::endl;
  const auto t0 = std::chrono::steady_clock::now();
  const bool report_only = r.count("report-only") > 0;
  if (report_only) {
    for (auto& j : list) j.status = 0;
  } else {
    // Each fill level's runs start from its settled bed (unless --own-beds), kept in DIR/beds: a study of
    // the same scenes with the other engine, or run again, settles nothing, and both engines start alike.
    for (auto& j : list) {
      std::vector<std::string> sets = sets_with_shared_bed(r, j.scene, j.sets, dir);
      if (sets.size() != j.sets.size()) j.sets = sets, j.scene = load_scene(j.path, j.sets);
    }
    std::vector<ChildRun> runs;
    // Launch order by expected work, particles x simulated time: the 15 % run starts first.
    for (const auto& j : list)
      runs.push_back({j.name, j.path, j.sets, join_path(join_path(dir, "runs"), j.name), j.scene.resolved_toml,
                      child_run_cost(j.scene)});
    if (!run_children(runs, jobs, quiet(r), r.count("restart") > 0)) {
      std::cerr << "millsim study: interrupted; the stopped runs left checkpoints: the same command resumes them (finished runs are kept)" << std::endl;
      return kExitInterrupted;
    }
    for (size_t k = 0; k < list.size(); ++k) list[k].status = runs[k].status, list[k].wall_s = runs[k].wall_s, list[k].reuse = runs[k].reuse;
  }

  std::vector<StudyCase> cases;
  bool failed = false;
  std::vector<std::string> verdicts;
  StudySettings st;
  // The runs' summary.json files are read back (with --report-only, whatever the folder holds) by the one
  // summary reader: an entry of an unexpected type is bad input naming the file and the entry.
  for (const auto& j : list) {
    const std::string run_dir = "runs/" + j.name;
    const std::string sp = join_path(dir, run_dir + "/summary.json");
    if (!std::ifstream(sp))
      throw RunError("study run " + j.name + " wrote no summary.json (exit status " + std::to_string(j.status) + "; see " +
                     join_path(dir, run_dir + ".log") + ")");
    StudyCase c;
    c.scene = j.scene;
    c.run_dir = run_dir;
    c.summary = read_summary(sp);
    c.fill_pct = j.scene.coal.present ? 100 * j.scene.coal.fill_fraction : 0.0;
    c.theory = theory_at_fill(j.scene, c.fill_pct / 100, CosAlphaRounding::Exact);
    c.wall_s = j.wall_s;
    // A kept or resumed run's cost is what its summary says (all its segments), not this invocation's share.
    if (report_only || j.reuse != RunReuse::Start) c.wall_s = c.summary.has("wall_s") ? c.summary.number("wall_s") : 0.0;
    // flights.csv, read once: ball C's first flight, and theta_B's batch means over blocks of detachment
    // time up to one median flight before the end (a ball that leaves the shell later has no landing in the
    // run, and the last block would be short of landings by construction).
    const std::string flights_path = join_path(dir, run_dir + "/flights.csv");
    const bool have_flights = bool(std::ifstream(flights_path));
    const std::vector<FlightRow> flights = have_flights ? read_flights_csv(flights_path) : std::vector<FlightRow>{};
    c.ball_c_flight = first_flight(flights, int(c.summary.count("ball_C", -1)), j.scene.run.startup_s);
    const double flight_s = c.summary.has("flight_time_median_s") ? c.summary.number("flight_time_median_s") : 0.0;
    if (have_flights)
      c.theta_b_blocks = theta_b_block_median(flights, j.scene.run.startup_s, j.scene.run.duration_s - (std::isfinite(flight_s) ? flight_s : 0.0),
                                              kStudyBlocks);
    // A run that did not finish is no data point: named, and left out of everything below.
    const bool partial = c.summary.flag("partial") || c.summary.flag("failed") || j.status != 0;
    if (partial) {
      const std::string why = c.summary.flag("failed")        ? "stopped by a health check: " + c.summary.text("failure")
                              : c.summary.flag("interrupted") ? "interrupted (" + c.summary.text("signal") + ")"
                              : j.status != 0                 ? "exit status " + std::to_string(j.status)
                                                              : "partial (its summary.json)";
      st.excluded.push_back(j.name + " (" + run_dir + "): " + why);
      failed = true;
      continue;
    }
    cases.push_back(std::move(c));
  }
  for (const auto& e : st.excluded)
    std::cerr << "millsim study: left out of every table, fit and figure (the run did not finish): " << e << std::endl;
  st.engine = engine;
  st.fidelity = fidelity;
  st.overrides = list.front().sets;
  st.jobs = jobs;
  st.wall_s = report_only ? 0.0 : std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::sort(cases.begin(), cases.end(), [](const StudyCase& a, const StudyCase& b) { return a.fill_pct < b.fill_pct; });
  write_fig5(dir, cases, engine);
  verdicts = write_study_report(dir, cases, st);
  if (report_only)
    std::cout << "millsim study: report rewritten from the " << list.size() << " stored runs; wrote " << join_path(dir, "report.md") << "\n";
  else
    std::cout << "millsim study: " << list.size() << " runs in " << int(st.wall_s) << " s; wrote " << join_path(dir, "report.md") << "\n";
  for (const auto& v : verdicts) std::cout << "  " << v << "\n";
  if (failed)
    std::cerr << "millsim study: " << st.excluded.size() << " of " << list.size()
              << " runs did not finish; report.md names them and rests on the others only (exit status " << kExitRun << ")" << std::endl;
  return failed ? kExitRun : 0;
}

}  // namespace millsim::app
