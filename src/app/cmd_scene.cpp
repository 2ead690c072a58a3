// millsim charge SCENE [--out DIR], millsim check SCENE and millsim keys [--markdown]
#include <iostream>

#include "app/cli_util.h"
#include "app/commands.h"
#include "charge/charge.h"
#include "observe/measurement_catalogue.h"
#include "report/charge_report.h"
#include "report/particles_csv.h"
#include "charge/psd_csv.h"
#include "report/scene_keys_text.h"
#include "scene/scene_loader.h"
#include "scene/scene_schema.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim::app {
namespace {

/// SCENE and --set, as charge and check take them.
void add_scene_options(cxxopts::Options& opts) {
  add_scene_option(opts);
  add_set_option(opts);
}

}  // namespace

int cmd_charge(int argc, char** argv) {
  cxxopts::Options opts(argv[0], "Build the charge of one slice (balls, coal, loose packing) and report what was built.");
  add_scene_options(opts);
  opts.add_options()("out", "also write DIR/particles.csv (id,species (0 ball, 1 coal),x_m,y_m,z_m,radius_m,mass_kg) and DIR/psd.csv (the size classes); none by default",
                     cxxopts::value<std::string>());
  cxxopts::ParseResult r;
  if (!parse_command(opts, argc, argv, r)) return 0;
  const Scene scene = load_scene(scene_arg(r, argv[0]), set_args(r));
  const Charge charge = build_charge(scene);
  print_charge_report(std::cout, scene, charge.report);
  const std::string dir = text_arg(r, "out");
  if (!dir.empty()) {
    make_output_dir(dir);
    write_particles_csv(join_path(dir, "particles.csv"), charge.particles);
    write_psd_csv(join_path(dir, "psd.csv"), charge.report);
    std::cout << "wrote " << join_path(dir, "particles.csv") << " and " << join_path(dir, "psd.csv") << "\n";
  }
  return 0;
}

int cmd_check(int argc, char** argv) {
  cxxopts::Options opts(argv[0], "Parse and validate a scene (includes and --set applied) and print it resolved.");
  add_scene_options(opts);
  cxxopts::ParseResult r;
  if (!parse_command(opts, argc, argv, r)) return 0;
  const Scene scene = load_scene(scene_arg(r, argv[0]), set_args(r));
  std::cout << "# " << scene.source_path << ": valid\n"
            << "# every key the scene uses, resolved (includes, defaults and --set applied), with its unit and where it was set\n"
            << resolved_scene_keys(scene);
  return 0;
}

int cmd_keys(int argc, char** argv) {
  cxxopts::Options opts(argv[0],
                        "Print the reference of every scene key: type, default, unit, allowed values, meaning.\n"
                        "With --summary: every entry of a run's summary.json (kind, unit, meaning) instead.");
  opts.add_options()("markdown", "print it as the markdown table of docs/scenes.md")(
      "summary", "print the catalogue of summary.json entries (the table of docs/summary.md)");
  cxxopts::ParseResult r;
  if (!parse_command(opts, argc, argv, r)) return 0;
  if (r.count("summary")) {
    std::cout << measurement_catalogue_markdown();
    return 0;
  }
  if (r.count("markdown")) {
    std::cout << scene_keys_markdown();
    return 0;
  }
  std::cout << scene_keys_text();
  return 0;
}

}  // namespace millsim::app
