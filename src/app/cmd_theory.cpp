// millsim theory SCENE --fill 0,5,10,15 [--rounding paper] --out DIR
#include <iostream>

#include "app/cli_util.h"
#include "app/commands.h"
#include "report/theory_fill_table.h"
#include "scene/scene_loader.h"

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
  opts.parse_positional({"scene"});
  opts.positional_help("SCENE");
  cxxopts::ParseResult r;
  if (!parse_command(opts, argc, argv, r)) return 0;

  const CosAlphaRounding rounding = parse_cos_alpha_rounding(r["rounding"].as<std::string>(), "--rounding");
  const std::vector<double> fills = parse_number_list(r["fill"].as<std::string>(), "--fill");
  const std::string dir = out_arg(r, "millsim theory");
  const Scene scene = load_scene(resolve_scene_path(r["scene"].as<std::string>()), set_args(r));
  check_theory_fills(scene, fills, "--fill");
  report_theory(scene, fills, rounding, dir, std::cout);
  return 0;
}

}  // namespace millsim::app
