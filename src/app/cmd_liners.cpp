// millsim liners [SCENE] --out DIR [--engine dem|bullet] [--duration S] [--jobs N] [--set k=v ...]
// The paper's 0 % mill over a table of liners and wall contacts (run/liner_study.h), judged against what the
// paper says about its charge; writes DIR/liners.csv, liners.md, liners.png and a run folder per liner.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <thread>

#include "app/child_runs.h"
#include "app/cli_util.h"
#include "app/commands.h"
#include "report/study_report.h"
#include "run/liner_study.h"
#include "scene/scene_loader.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim::app {

int cmd_liners(int argc, char** argv) {
  cxxopts::Options opts(argv[0],
                        "Liner study: run the paper's 0 % mill (default scenes/paper/fill0.toml) with each liner and wall contact of\n"
                        "the table (bare faceted shell at wall friction 0.5, 0.8, 1.0 with and without rolling resistance; 36 and 72\n"
                        "shallow bars; the 24 bars of 6 x 8 cm) and judge each against the paper's statements about its charge\n"
                        "(cataracting, detachment at the theory's angle, ball C riding the wall, industrial power).\n"
                        "Writes DIR/liners.csv, liners.md, liners.png and DIR/runs/<liner>/.");
  opts.add_options()("scene", "the 0 % scene", cxxopts::value<std::string>()->default_value(scenes_dir() + "/paper/fill0.toml"));
  add_out_option(opts, "output directory", "out/liners");
  add_engine_option(opts, "engine: bullet or dem", "dem");
  opts.add_options()("duration", "rotation time of every run, s", cxxopts::value<double>()->default_value("4"))(
      "jobs", "runs in parallel (0 = one per core)", cxxopts::value<int>()->default_value("0"))(
      "report-only", "do not run: rewrite the table and figure from the runs already in DIR/runs")(
      "restart", "run every liner from the start (by default finished runs are kept, interrupted ones resumed)");
  add_bed_option(opts);
  add_set_option(opts, "override a scene key in every run, section.key=value (repeatable)");
  add_quiet_option(opts);
  opts.add_options()("h,help", "print this help");
  opts.parse_positional({"scene"});
  opts.positional_help("[SCENE]");
  auto r = parse_or_throw(opts, argc, argv);
  if (handle_help(opts, r)) return 0;
  const std::string path = resolve_scene_path(r["scene"].as<std::string>());
  const std::string dir = out_arg(r, "millsim liners");
  const std::string engine = engine_kind_name(parse_engine(r["engine"].as<std::string>()));
  const double duration = r["duration"].as<double>();
  if (!(duration > 0)) throw InputError("millsim liners: --duration: must be > 0 s");
  const int jobs = jobs_arg(r);
  const std::vector<std::string> user = set_args(r);

  // Every liner's scene, loaded and validated before anything runs.
  std::vector<LinerResult> results;
  std::vector<ChildRun> children;
  for (const LinerVariant& v : liner_variants()) {
    std::vector<std::string> sets = {"outputs.tracker=true", "outputs.profile=true", "outputs.shell_impacts=true", "engine.kind=" + engine,
                                     "run.duration_s=" + std::to_string(duration)};
    sets.insert(sets.end(), v.sets.begin(), v.sets.end());
    sets.insert(sets.end(), user.begin(), user.end());
    if (engine == "dem" && jobs > 1) sets.push_back("engine.dem.threads=" + std::to_string(std::max(1u, std::thread::hardware_concurrency() / unsigned(jobs))));
    LinerResult res;
    res.variant = v;
    res.scene = load_scene(path, sets);
    if (res.scene.coal.present && res.scene.coal.fill_fraction > 0)
      throw InputError(path + ": the liner study runs the empty mill (fill 0 %); allowed: a scene without coal, such as scenes/paper/fill0.toml");
    children.push_back({v.name, path, sets, join_path(join_path(dir, "runs"), v.name), res.scene.resolved_toml});
    results.push_back(std::move(res));
  }
  make_output_dir(dir);
  make_output_dir(join_path(dir, "runs"));
  const bool report_only = r.count("report-only") > 0;
  if (!quiet(r))
    std::cerr << "millsim liners: " << children.size() << " liners, engine " << engine << ", " << duration << " s each, " << jobs << " in parallel -> "
              << dir << std::endl;
  if (!report_only) {
    for (size_t k = 0; k < children.size(); ++k) {
      const std::vector<std::string> sets = sets_with_shared_bed(r, results[k].scene, children[k].sets, dir);
      if (sets.size() != children[k].sets.size()) children[k].sets = sets, results[k].scene = load_scene(path, sets), children[k].scene_toml = results[k].scene.resolved_toml;
    }
    if (!run_children(children, jobs, quiet(r), r.count("restart") > 0)) {
      std::cerr << "millsim liners: interrupted; the stopped runs left checkpoints: the same command resumes them" << std::endl;
      return kExitInterrupted;
    }
  }
  bool failed = false;
  for (size_t k = 0; k < results.size(); ++k) {
    LinerResult& res = results[k];
    const std::string run_dir = children[k].out_dir;
    const std::string sp = join_path(run_dir, "summary.json");
    if (!std::ifstream(sp)) throw RunError("liner run " + res.variant.name + " wrote no summary.json (see " + run_dir + ".log)");
    res.summary = read_summary(sp);
    res.wall_s = res.summary.has("wall_s") ? res.summary.number("wall_s") : 0.0;
    res.ball_c = read_first_flight(join_path(run_dir, "flights.csv"), int(res.summary.count("ball_C", -1)), res.scene.run.startup_s);
    failed = failed || res.summary.flag("failed") || (!report_only && children[k].status != 0);
    judge_liner(res);
  }
  const std::vector<std::string> best = write_liner_report(dir, results, engine);
  std::cout << "millsim liners: " << results.size() << " liners; wrote " << join_path(dir, "liners.md") << "\n  meet all four statements: ";
  if (best.empty()) std::cout << "none";
  for (size_t i = 0; i < best.size(); ++i) std::cout << (i ? ", " : "") << best[i];
  std::cout << "\n";
  return failed ? kExitRun : 0;
}

}  // namespace millsim::app
