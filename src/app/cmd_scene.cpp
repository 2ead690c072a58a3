// millsim charge SCENE [--out DIR], millsim check SCENE and millsim keys [--markdown]
#include <iostream>

#include "app/cli_util.h"
#include "app/commands.h"
#include "charge/charge.h"
#include "observe/measurement_catalogue.h"
#include "report/charge_report.h"
#include "scene/scene_loader.h"
#include "scene/scene_schema.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim::app {
namespace {

void add_scene_options(cxxopts::Options& opts) {
  opts.add_options()("scene", "scene file", cxxopts::value<std::string>())("set", "override a scene key, section.key=value (repeatable)",
                                                                           cxxopts::value<std::vector<std::string>>())("h,help", "print this help");
  opts.parse_positional({"scene"});
  opts.positional_help("SCENE");
}

Scene scene_from(const cxxopts::ParseResult& r, const std::string& prog) {
  if (!r.count("scene")) throw InputError(prog + ": no SCENE given; allowed: a scene file such as scenes/paper/fill0.toml");
  std::vector<std::string> sets;
  if (r.count("set")) sets = r["set"].as<std::vector<std::string>>();
  return load_scene(resolve_scene_path(r["scene"].as<std::string>()), sets);
}

}  // namespace

int cmd_charge(int argc, char** argv) {
  cxxopts::Options opts(argv[0], "Build the charge of one slice (balls, coal, loose packing) and report what was built.");
  add_scene_options(opts);
  opts.add_options()("out", "also write DIR/particles.csv (id,species (0 ball, 1 coal),x_m,y_m,z_m,radius_m,mass_kg); none by default",
                     cxxopts::value<std::string>()->default_value(""));
  auto r = parse_or_throw(opts, argc, argv);
  if (handle_help(opts, r)) return 0;
  const Scene scene = scene_from(r, argv[0]);
  const Charge charge = build_charge(scene);
  print_charge_report(std::cout, scene, charge.report);
  const std::string dir = r["out"].as<std::string>();
  if (!dir.empty()) {
    make_output_dir(dir);
    AtomicFile f(join_path(dir, "particles.csv"));
    // Species as the codes of the .msf frames and the VTK files (0 = ball, 1 = coal), so that one mapping
    // serves them all; id = the particle's index in a run's frames (docs/outputs.md).
    f << "id,species,x_m,y_m,z_m,radius_m,mass_kg\n";
    for (size_t i = 0; i < charge.particles.size(); ++i) {
      const auto& p = charge.particles[i];
      f << i << "," << int(p.species) << "," << p.position_m.x() << "," << p.position_m.y() << "," << p.position_m.z() << "," << p.radius_m << ","
        << p.mass_kg << "\n";
    }
    f.commit();
    std::cout << "wrote " << join_path(dir, "particles.csv") << "\n";
  }
  return 0;
}

int cmd_check(int argc, char** argv) {
  cxxopts::Options opts(argv[0], "Parse and validate a scene (includes and --set applied) and print it resolved.");
  add_scene_options(opts);
  auto r = parse_or_throw(opts, argc, argv);
  if (handle_help(opts, r)) return 0;
  const Scene scene = scene_from(r, argv[0]);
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
      "summary", "print the catalogue of summary.json entries (the table of docs/summary.md)")("h,help", "print this help");
  auto r = parse_or_throw(opts, argc, argv);
  if (handle_help(opts, r)) return 0;
  if (r.count("summary")) {
    std::cout << measurement_catalogue_markdown();
    return 0;
  }
  if (r.count("markdown")) {
    std::cout << scene_keys_markdown();
    return 0;
  }
  for (const SceneKey& k : scene_keys()) {
    std::string def = k.required ? "required" : k.get ? format_value(k.def) + (k.unit_suffix()) : k.def_note;
    if (k.get && !k.def_note.empty()) def += " (" + k.def_note + ")";
    std::cout << k.dotted() << " = " << def << "\n    " << key_type_name(k.type) << "; allowed: " << k.allowed()
              << (k.limits.empty() ? "" : "; " + k.limits) << "\n    " << k.meaning << "\n";
  }
  return 0;
}

}  // namespace millsim::app
