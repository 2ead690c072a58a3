// millsim study [SCENES...] --out DIR [--engine bullet|dem] [--fidelity default|full|resolved] [--set k=v ...]
// Runs the paper's fill levels (in parallel processes), then writes the paper's tables, figures and report.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "app/cli_util.h"
#include "app/commands.h"
#include "report/study_sweep.h"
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
                theta_text(c.summary.number("theta_B_median_deg"), 1, "-") + "° (theory " + theta_text(c.theory.theta_deg) + "°)";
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
  opts.parse_positional({"scenes"});
  opts.positional_help("[SCENES...]");
  cxxopts::ParseResult r;
  if (!parse_command(opts, argc, argv, r)) return 0;
  StudyRequest q;
  q.engine = engine_kind_name(parse_engine(r["engine"].as<std::string>()));
  q.fidelity = r["fidelity"].as<std::string>();
  q.dir = out_arg(r, "millsim study");
  if (r.count("scenes"))
    for (const auto& p : r["scenes"].as<std::vector<std::string>>()) q.scene_paths.push_back(resolve_scene_path(p));
  else
    for (int f : {0, 5, 10, 15}) q.scene_paths.push_back(scenes_dir() + "/paper/fill" + std::to_string(f) + ".toml");
  q.sets = set_args(r);
  // Each fill level's runs start from its settled bed (unless --own-beds), kept in DIR/beds: a study of
  // the same scenes with the other engine, or run again, settles nothing, and both engines start alike.
  q.sweep = sweep_args(r, q.dir, jobs_arg(r));
  q.report_only = r.count("report-only") > 0;
  q.figures = write_fig5;
  return run_study(q);
}

}  // namespace millsim::app
