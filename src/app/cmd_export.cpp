// millsim export liggghts SCENE --out DIR [--full-length] [--np N] [--dump-every S] [--set k=v ...]
// Writes the scene as an MPI-ready LIGGGHTS case (see liggghts/liggghts_case.h).
// millsim export liner SCENE --out FILE.stl [--set k=v ...]
// Writes the scene's liner as a binary STL (engine/liner_profile.h), the file mill.liner.kind = "stl" reads.
#include <iostream>

#include "app/cli_util.h"
#include "app/commands.h"
#include "charge/charge.h"
#include "engine/drum_geometry.h"
#include "engine/liner_mesh.h"
#include "engine/liner_profile.h"
#include "io/stl_file.h"
#include "liggghts/liggghts_case.h"
#include "scene/scene_loader.h"
#include "util/error.h"

namespace millsim::app {

namespace {

/// millsim export liner SCENE --out FILE.stl: the scene's liner as a binary STL that mill.liner.kind = "stl" reads.
int export_liner(int argc, char** argv) {
  cxxopts::Options opts("millsim export liner",
                        "Writes the liner of SCENE as a binary STL (m, drum axis on x, drum angle 0, normals into the drum) that\n"
                        "mill.liner.kind = \"stl\" reads: a bars liner as its staves' polygon with the bars cut in (two triangles per\n"
                        "face, from x = -l/2 - t/2 to +l/2 + t/2, t the stave thickness), a wave or STL liner as its mesh. docs/liners.md");
  add_scene_option(opts);
  add_out_option(opts, "the STL file");
  add_set_option(opts);
  cxxopts::ParseResult r;
  if (!parse_command(opts, argc, argv, r)) return 0;
  const std::string path = scene_arg(r, "millsim export liner", "scenes/paper/fill0.toml");
  const std::string out = out_arg(r, "millsim export liner", "an STL file");
  const Scene scene = load_scene(path, set_args(r));
  const DrumGeometry g = make_drum_geometry(scene);
  const std::vector<Triangle> tris = liner_triangles(g);
  const LinerMesh mesh = make_liner_mesh(tris, liner_mesh_limits(scene), "the liner of " + path);  // what the reader will ask of it, checked before writing
  write_stl_binary(out, scene.name + " liner", tris);
  std::cout << "millsim export liner: " << tris.size() << " triangles, " << mesh.facets << " facets, radius " << mesh.min_radius_m << " to "
            << mesh.max_radius_m << " m, x " << mesh.x_min_m << " to " << mesh.x_max_m << " m; wrote " << out << "\n";
  return 0;
}

}  // namespace

int cmd_export(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help") {
    std::cout << "usage: millsim export liggghts SCENE --out DIR [--full-length] [--np N] [--dump-every S] [--set k=v ...]\n"
                 "       millsim export liner SCENE --out FILE.stl [--set k=v ...]\n"
                 "  liggghts: a LIGGGHTS 3.8 case (input script, STL meshes, particles, run.sh) of the scene; see millsim export liggghts --help\n"
                 "  liner: the scene's liner as a binary STL for mill.liner.kind = \"stl\"; see millsim export liner --help\n";
    return argc < 2 ? 2 : 0;
  }
  const std::string target = argv[1];
  if (target == "liner") return export_liner(argc - 1, argv + 1);
  if (target != "liggghts") throw InputError("millsim export: '" + target + "' is not allowed; allowed: liggghts, liner");
  cxxopts::Options opts("millsim export liggghts",
                        "Writes SCENE as a LIGGGHTS 3.8 case for MPI: in.mill, particles.data (millsim's charge), meshes/*.stl\n"
                        "(shell staves, lifter bars, end walls), run.sh (mpirun -np N liggghts) and millsim_case.json. The contact\n"
                        "law is millsim's spring-dashpot engine's (linear: hooke/stiffness; Hertz-Mindlin: hertz; tangential history), its mapping stated in\n"
                        "in.mill. Read the results back with millsim analyse liggghts DIR --out OUT.");
  add_scene_option(opts);
  add_out_option(opts, "case directory");
  opts.add_options()("full-length", "the whole mill length instead of the scene's slice")("np", "MPI ranks run.sh starts by default",
                                                                                          cxxopts::value<int>()->default_value("2"))(
      "dump-every", "particle dump and torque interval, s (0 = the scene's outputs.timeseries_every_s)",
      cxxopts::value<double>()->default_value("0"));
  add_set_option(opts);
  cxxopts::ParseResult r;
  if (!parse_command(opts, argc - 1, argv + 1, r)) return 0;
  const std::string path = scene_arg(r, "millsim export liggghts", "scenes/lab/lab_mill.toml");
  const std::string out_dir = out_arg(r, "millsim export liggghts", "a case directory");
  std::vector<std::string> sets = set_args(r);
  if (r.count("full-length")) sets.push_back("run.slice_length_m=" + std::to_string(load_scene(path, sets).mill.length_m));
  sets.push_back("engine.kind=dem");
  const Scene scene = load_scene(path, sets);
  const double every = r["dump-every"].as<double>();
  if (!(every >= 0)) throw InputError("--dump-every: must be >= 0 s");
  LiggghtsCaseOptions o;
  o.ranks = r["np"].as<int>();
  o.dump_every_s = every;
  const Charge charge = build_charge(scene);
  const LiggghtsCaseInfo info = write_liggghts_case(scene, charge, out_dir, o);
  std::cout << "millsim export liggghts: " << info.particles << " particles, dt " << info.dt_s << " s, " << info.total_steps << " steps ("
            << info.settle_steps << " settling), a dump every " << info.dump_every_steps << " steps (" << info.dumps << " dumps); wrote " << out_dir
            << "\n  run it: sh " << out_dir << "/run.sh   (NP=4 sh run.sh for 4 ranks)\n";
  return 0;
}

}  // namespace millsim::app
