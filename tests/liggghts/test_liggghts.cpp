// The LIGGGHTS export and its analysis: the drum meshes, the dump reader, and a few hundred balls of the
// lab mill exported, run by LIGGGHTS under `mpirun -np 2`, analysed, and compared with millsim's own
// spring-dashpot engine on the same scene. CI installs liggghts and openmpi-bin (.ci/packages.txt).
#include <doctest/doctest.h>

#include "observe/measurements.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_helpers.h"
#include "engine/dem/dem_contact_model.h"
#include "engine/drum_geometry.h"
#include "engine/drum_mesh.h"
#include "liggghts/liggghts_replay.h"
#include "scene/scene_loader.h"

using namespace millsim;
using namespace millsim::test;
namespace fs = std::filesystem;

namespace {
const std::string kLab = std::string(MILLSIM_SCENES_DIR) + "/lab/lab_mill.toml";
const std::string kShortBase = " --set run.settle_s=0.2 --set run.spinup_s=0.1 --set run.startup_s=0.2 --set run.duration_s=0.4";
}  // namespace

TEST_SUITE("liggghts") {
  TEST_CASE("drum meshes: every triangle faces into the drum, the shell and end walls close round the charge") {
    const Scene s = load_scene(kLab);
    const DrumGeometry g = make_drum_geometry(s);
    const DrumMesh m = make_drum_mesh(g, 72);
    CHECK(m.shell.size() == 2 * g.staves.size());
    CHECK(m.lifters.size() == 6 * g.lifters.size());
    CHECK(m.end_walls.size() == 2 * 72);
    for (const auto& t : m.shell) {
      const Eigen::Vector3d c = (t.a + t.b + t.c) / 3.0;
      CHECK(t.normal().dot(-Eigen::Vector3d(0, c.y(), c.z()).normalized()) > 0.99);  // towards the axis
      CHECK(Eigen::Vector2d(c.y(), c.z()).norm() <= g.shell_corner_radius_m() + 1e-9);
    }
    for (const auto& t : m.end_walls) CHECK(t.normal().x() * t.a.x() < 0);  // towards x = 0
    for (const auto& t : m.lifters) {
      const Eigen::Vector3d c = (t.a + t.b + t.c) / 3.0;
      CHECK(Eigen::Vector2d(c.y(), c.z()).norm() < s.mill.radius_m + 1e-9);
    }
  }

  TEST_CASE("the dump reader names the file and line of a bad dump") {
    const std::string dir = temp_dir("dump");
    fs::create_directories(dir);
    std::ofstream(dir + "/d.txt") << "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
                                     "ITEM: ATOMS id type radius mass x y z vx vy vz omegax omegay omegaz\n"
                                     "2 1 0.01 0.03 0.1 0.2 0.3 1 2 3 4 5 6\n1 2 0.02 0.05 0 0 0 0 0 0 0 0 0\n";
    const LiggghtsDump d = read_liggghts_dump(dir + "/d.txt");
    CHECK(d.step == 10);
    REQUIRE(d.id.size() == 2);
    CHECK(d.id[0] == 2);
    CHECK(d.x_m[0].z() == 0.3);
    CHECK(d.omega_rad_s[0].z() == 6.0);
    std::ofstream(dir + "/bad.txt")
        << "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS id type radius mass x y z vx vy vz omegax omegay omegaz\n1 1 0.01\n";
    CHECK_THROWS_WITH(read_liggghts_dump(dir + "/bad.txt"), doctest::Contains("bad.txt:6: not 13 numbers"));
    fs::remove_all(dir);
  }

  TEST_CASE("export, mpirun -np 2 liggghts, analyse: the lab mill against millsim's DEM engine, linear and Hertz-Mindlin") {
    REQUIRE_MESSAGE(run_shell("command -v liggghts && command -v mpirun").status == 0,
                    "liggghts or mpirun is not installed: .ci/install-deps installs them (liggghts, openmpi-bin)");
    for (const std::string law : {"linear", "hertz_mindlin"}) {
    INFO("contact law " << law);
    const std::string kShort = kShortBase + " --set engine.dem.contact_law=" + law;
    const std::string dir = temp_dir("liggghts_case"), out = temp_dir("liggghts_out"), dem = temp_dir("liggghts_dem");
    // Refusals first: nothing is written.
    CHECK(run("export vtk " + kLab + " --out " + dir).status == 2);
    Result e = run("export liggghts " + kLab + kShort + " --np 1 --out " + dir);  // run below on 2 ranks all the same
    INFO(e.output);
    REQUIRE(e.status == 0);
    for (const char* f : {"in.mill", "particles.data", "run.sh", "millsim_case.json", "meshes/shell.stl", "meshes/liner.stl", "meshes/end_walls.stl"})
      CHECK(fs::exists(fs::path(dir) / f));
    const std::string script = slurp(dir + "/in.mill");
    if (law == "hertz_mindlin") {
      // The exact mapping: the materials' moduli per type, and the restitution whose LIGGGHTS beta is alpha / sqrt(5).
      CHECK(script.find("pair_style gran model hertz tangential history") != std::string::npos);
      CHECK(script.find("youngsModulus peratomtype 17800000 17800000 17800000 17800000") != std::string::npos);
      const double beta = hertz_damping_for_restitution(0.3) / std::sqrt(5.0);
      char e_l[32];
      std::snprintf(e_l, sizeof e_l, "%.10g", std::exp(-M_PI * beta / std::sqrt(1 - beta * beta)));
      CHECK(script.find(std::string("coefficientRestitution peratomtypepair 4 &\n    ") + e_l) != std::string::npos);
    } else {
      CHECK(script.find("pair_style gran model hooke/stiffness tangential history") != std::string::npos);
    }
    Result not_run = run("analyse liggghts " + dir + " --out " + out);
    CHECK(not_run.status == 2);
    CHECK(not_run.output.find("dumps") != std::string::npos);
    CHECK_FALSE(fs::exists(out));

    Result lig = run_shell("NP=2 sh " + dir + "/run.sh");
    INFO(lig.output.substr(lig.output.size() > 3000 ? lig.output.size() - 3000 : 0));
    REQUIRE(lig.status == 0);
    Result a = run("analyse liggghts " + dir + " --out " + out);
    INFO(a.output);
    REQUIRE(a.status == 0);
    const Measurements j = read_summary((fs::path(out) / "summary.json").string());
    CHECK(j.text("engine") == "liggghts");
    CHECK(j.count("particles") == 289);
    CHECK(j.count("liggghts_ranks") == 2);  // the ranks of its log ("on 2 procs"), not the export's --np (1)
    CHECK(j.text("liggghts_ranks_from") == "log.liggghts");
    CHECK(j.number("liggghts_wall_s") > 0);
    CHECK(j.count("escaped") == 0);
    CHECK(j.number("torque_balance_rel_error") < 0.05);  // the interval-mean torque against the frames' dL/dt
    // The same scene through millsim's spring-dashpot engine: the same contact law, so the same charge.
    Result d = run("run " + kLab + kShort + " --set engine.kind=dem --quiet --out " + dem);
    REQUIRE(d.status == 0);
    const Measurements k = read_summary((fs::path(dem) / "summary.json").string());
    const double p_lig = j.number("power_W_per_m"), p_dem = k.number("power_W_per_m");
    INFO("power W/m: LIGGGHTS ", p_lig, ", millsim DEM ", p_dem);
    CHECK(p_lig > 0);
    CHECK(std::abs(p_lig - p_dem) < 0.15 * p_dem);
    CHECK(std::abs(j.number("com_y_m") - k.number("com_y_m")) < 0.02);
    CHECK(std::abs(j.number("com_z_m") - k.number("com_z_m")) < 0.02);
    MESSAGE(law << ": power W/m LIGGGHTS " << p_lig << ", millsim DEM " << p_dem << "; centre of mass (y, z) LIGGGHTS (" << j.number("com_y_m")
                << ", " << j.number("com_z_m") << "), DEM (" << k.number("com_y_m") << ", " << k.number("com_z_m") << ") m");
    fs::remove_all(dir), fs::remove_all(out), fs::remove_all(dem);
    }
  }
}
