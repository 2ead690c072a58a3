// millsim theory SCENE --fill 0,5,10,15 [--rounding paper] --out DIR
#include <iostream>

#include "app/cli_util.h"
#include "app/commands.h"
#include "report/theory_report.h"
#include "scene/scene_loader.h"
#include "scene/static_bed.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim::app {

int cmd_theory(int argc, char** argv) {
  cxxopts::Options opts(argv[0],
                        "The paper's theory (Sect. 2): the detachment point G, the flight parabola, the collision\n"
                        "point D on the static bed, the nearest shell point B and its angle theta, per fill level.");
  opts.add_options()("scene", "scene file (its mill, speed and ball load are used)", cxxopts::value<std::string>()->default_value("paper/mill.toml"))(
      "fill", "fill levels to tabulate, percent per Eq. (1)", cxxopts::value<std::string>()->default_value("0,5,10,15"))(
      "rounding", "cos(alpha) evaluation: exact, or paper (rounded to 0.01 as the paper did)", cxxopts::value<std::string>()->default_value("exact"));
  add_set_option(opts);
  add_out_option(opts, "output directory for theory.csv and fig3_theta_theory.png", "out/theory");
  opts.add_options()("h,help", "print this help");
  opts.parse_positional({"scene"});
  opts.positional_help("SCENE");
  auto r = parse_or_throw(opts, argc, argv);
  if (handle_help(opts, r)) return 0;

  const std::string rounding_text = r["rounding"].as<std::string>();
  if (rounding_text != "exact" && rounding_text != "paper")
    throw InputError("--rounding: '" + rounding_text + "' is not allowed; allowed: exact, paper");
  const CosAlphaRounding rounding = rounding_text == "paper" ? CosAlphaRounding::Paper : CosAlphaRounding::Exact;
  const std::vector<double> fills = parse_number_list(r["fill"].as<std::string>(), "--fill");
  const std::string dir = out_arg(r, "millsim theory");
  const Scene scene = load_scene(resolve_scene_path(r["scene"].as<std::string>()), set_args(r));
  // The theory's flights are parabolas under gravity: without it there is no detachment, no flight, no figure.
  if (!(scene.run.gravity_m_s2 > 0))
    throw InputError(scene.where("run.gravity_m_s2") + ": run.gravity_m_s2: " + std::to_string(scene.run.gravity_m_s2) +
                     " m/s^2 gives the theory no flight; allowed: a gravity > 0 m/s^2 for millsim theory");
  const double fmax = 100 * max_fill_below_axis(scene);
  for (double f : fills)
    if (!(f >= 0 && f <= fmax))
      throw InputError("--fill: " + std::to_string(f) + " % is out of range; allowed: 0 <= fill <= " + std::to_string(fmax) +
                       " % (bed surface below the mill axis)");

  const auto rows = theory_table(scene, fills, rounding);
  make_output_dir(dir);
  std::cout << "millsim theory: scene " << scene.source_path << ", R = " << scene.mill.radius_m << " m, omega = " << scene.mill.speed_rad_s
            << " rad/s (" << 100 * scene.speed_fraction_critical() << " % of critical)\n";
  print_theory_table(std::cout, rows, rounding);
  write_theory_outputs(scene, rows, rounding, dir, "theory.csv");
  std::cout << "wrote " << join_path(dir, "theory.csv") << ", " << join_path(dir, "fig3_theta_theory.png") << "\n";
  return 0;
}

}  // namespace millsim::app
