// Mesh liners (mill.liner.kind wave and stl): the profile of a bars drum, the DEM's facet contacts against the
// boxes they stand for, the wave liner, and both engines on the STL of a bars liner.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <random>
#include <vector>

#include "engine/dem/dem_walls.h"
#include "engine/drum_geometry.h"
#include "engine/drum_mesh.h"
#include "engine/liner_mesh.h"
#include "engine/liner_profile.h"
#include "engine_helpers.h"
#include "io/stl_file.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"
#include "util/hash.h"

namespace millsim {
namespace {

constexpr double kPi = std::numbers::pi;

/// The drum `g` (bars) with its liner as a mesh: the staves' polygon with the bars cut in, extruded.
DrumGeometry mesh_twin(const DrumGeometry& g) {
  DrumGeometry m = g;
  m.staves.clear();
  m.lifters.clear();
  LinerMeshLimits lim;
  lim.half_length_m = g.half_length_m;
  lim.max_radius_m = kLinerRadiusAllowance * g.radius_m;
  m.mesh = std::make_shared<const LinerMesh>(make_liner_mesh(liner_triangles(g), lim, "the twin"));
  return m;
}

/// Sum of overlap x normal over the shell walls (not the end walls) touching a sphere, and their number.
struct Push {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int contacts = 0;
};
Push shell_push(const DemWalls& w, const Eigen::Vector3d& x, double r) {
  Push p;
  for (int k = 0; k < w.size(); ++k) {
    if (w.kind(k) != WallKind::Shell) continue;
    WallHit h;
    if (!w.touch(k, x, r, h)) continue;
    p.sum += h.overlap_m * h.normal;
    ++p.contacts;
  }
  return p;
}

/// Distance in the section from x (drum frame at angle 0) to the nearest corner of the stave polygon. m
double to_polygon_corner(const DrumGeometry& g, const Eigen::Vector3d& xd) {
  const int n = int(g.staves.size());
  double best = 1e9;
  for (int j = 0; j < n; ++j) {
    const double a = kPi * (2 * j + 1) / n;
    const Eigen::Vector3d c = g.radius_m / std::cos(kPi / n) * radial_dir(a);
    best = std::min(best, std::hypot(xd.y() - c.y(), xd.z() - c.z()));
  }
  return best;
}

bool inside_a_lifter(const DrumGeometry& g, const Eigen::Vector3d& xd) {
  for (const DrumBox& b : g.lifters) {
    const Eigen::Vector3d q = DrumGeometry::box_rotation(b, 0).transpose() * (xd - DrumGeometry::box_center(b, 0));
    if (std::abs(q.y()) < b.half_tangential_m && std::abs(q.z()) < b.half_radial_m) return true;
  }
  return false;
}

}  // namespace

TEST_SUITE("mesh_liner") {
  TEST_CASE("bars profile: the lab and paper liners as closed meshes, one facet per face") {
    for (const char* path : {MILLSIM_SCENES_DIR "/lab/lab_mill.toml", MILLSIM_SCENES_DIR "/paper/fill0.toml"}) {
      const Scene s = load_scene(path, {});
      const DrumGeometry g = make_drum_geometry(s);
      const DrumGeometry m = mesh_twin(g);
      const int staves = int(g.staves.size()), bars = int(g.lifters.size());
      // Each bar adds its top and two sides and cuts one stave face in two or, over a polygon corner, replaces
      // the corner: faces = staves + 3 bars + (1 per bar on a face) or (0 over a corner).
      INFO(path << ": " << m.mesh->facets << " facets, " << staves << " staves, " << bars << " bars");
      CHECK(m.mesh->facets >= staves + 3 * bars);
      CHECK(m.mesh->facets <= staves + 4 * bars);
      CHECK(m.mesh->min_radius_m == doctest::Approx(g.radius_m - s.mill.liner.lifter_height_m).epsilon(1e-9));
      CHECK(m.mesh->max_radius_m == doctest::Approx(g.shell_corner_radius_m()).epsilon(1e-9));
    }
    // The paper's 36 bars sit on stave centres (72 staves): each cuts its face in two.
    const DrumGeometry paper = make_drum_geometry(load_scene(MILLSIM_SCENES_DIR "/paper/fill0.toml", {}));
    CHECK(mesh_twin(paper).mesh->facets == 72 + 36 * 4);
    // The lab's 8 bars at 22.5 + 45 k deg straddle the corners at 25 + 45 k deg of its 36 staves (10 deg each):
    // the two faces beside each bar are shortened, none is cut in two.
    const DrumGeometry lab = make_drum_geometry(load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {}));
    CHECK(mesh_twin(lab).mesh->facets == 36 + 8 * 3);
  }

  TEST_CASE("DEM facets: the same contacts as the boxes they stand for, at any drum angle") {
    // Random spheres near the lab mill's shell and bars: the facets' summed push (overlap x normal) equals the
    // boxes', contact for contact, except within a radius of a polygon corner (there the boxes, which overlap past
    // the corners, give a second face contact that the mesh does not: docs/mesh_liners.md).
    const Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {});
    const DrumGeometry g = make_drum_geometry(s);
    const DrumGeometry m = mesh_twin(g);
    const double r = 0.012;
    DemWalls boxes(g, r), facets(m, r);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    int compared = 0, touching = 0, edges = 0, two = 0;
    for (int trial = 0; trial < 20000; ++trial) {
      const double phi = 3 * u(rng);
      boxes.set_angle(phi);
      facets.set_angle(phi);
      const double a = kPi * u(rng), rho = g.radius_m - 0.035 + 0.04 * u(rng);
      const Eigen::Vector3d xd(0.8 * g.half_length_m * u(rng), -rho * std::sin(a), -rho * std::cos(a));
      if (to_polygon_corner(g, xd) < 1.5 * r || inside_a_lifter(g, xd)) continue;
      const Eigen::Vector3d x = drum_rotation(phi) * xd;
      const Push pb = shell_push(boxes, x, r), pm = shell_push(facets, x, r);
      ++compared;
      CHECK(pm.contacts == pb.contacts);
      CHECK((pm.sum - pb.sum).norm() < 1e-12);
      if (pb.contacts > 0) ++touching;
      if (pb.contacts > 1) ++two;
      // An edge contact: the push is not along any face normal (a bar's top corner).
      if (pb.contacts == 1 && std::abs(std::abs(pb.sum.normalized().dot(radial_dir(a + phi))) - 1) > 1e-3) ++edges;
      // Every touching facet is listed by near() (the wall list's candidates).
      std::vector<int> listed;
      facets.near(x, r, [&](int w) { listed.push_back(w); });
      for (int k = 0; k < facets.size(); ++k) {
        WallHit h;
        if (facets.kind(k) == WallKind::Shell && facets.touch(k, x, r, h)) CHECK(std::find(listed.begin(), listed.end(), k) != listed.end());
      }
    }
    MESSAGE(compared << " spheres compared, " << touching << " touching, " << two << " in a concave corner, " << edges << " on an edge");
    CHECK(touching > 2000);
    CHECK(two > 10);
    CHECK(edges > 50);
  }

  TEST_CASE("DEM facets: a face cut into triangles gives one contact across its seam; a centre behind a face is pushed out") {
    const Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {"mill.liner.lifters=0"});
    const DrumGeometry m = mesh_twin(make_drum_geometry(s));
    DemWalls w(m, 0.02);
    w.set_angle(0);
    const double R = s.mill.radius_m, r = 0.012;
    // Along x over the face of stave 0 (its diagonal runs from one end of the slice to the other and across).
    for (int k = 0; k <= 100; ++k) {
      const double x = -0.04 + 0.0008 * k, y = 0.012 * std::sin(0.37 * k);
      for (double gap : {0.011, 0.0119, -0.002}) {  // touching, grazing, centre behind the face
        const Push p = shell_push(w, Eigen::Vector3d(x, y, -(R - gap)), r);
        REQUIRE(p.contacts == 1);
        CHECK(p.sum.z() == doctest::Approx(r - gap).epsilon(1e-12));
        CHECK(std::abs(p.sum.y()) + std::abs(p.sum.x()) < 1e-12);
      }
    }
  }

  TEST_CASE("both engines: a ball dropped on the seam of a face's two triangles bounces as on the stave box") {
    // The bottom stave's face is cut along its diagonal, which passes under the drop point (0, 0): Bullet's
    // internal-edge map and the DEM's facets must give the face's contact (one, along its normal), as the box does.
    for (EngineKind kind : {EngineKind::Dem, EngineKind::Bullet}) {
      Scene bars = test::collision_scene(kind, 0.5, 0.0, 9.81);
      Scene mesh = bars;
      mesh.mill.liner.kind = LinerKind::Stl;
      LinerMeshLimits lim;
      lim.half_length_m = 0.5 * bars.run.slice_length_m;
      lim.max_radius_m = kLinerRadiusAllowance * bars.mill.radius_m;
      mesh.mill.liner.mesh = std::make_shared<const LinerMesh>(make_liner_mesh(liner_triangles(make_drum_geometry(bars)), lim, "the twin"));
      for (double v : {0.5, 2.0}) {
        const test::Collision a = test::wall_drop(bars, v), b = test::wall_drop(mesh, v);
        INFO(enum_name(kind) << " at " << v << " m/s: e " << a.restitution << " (box), " << b.restitution << " (mesh); contact " << a.contact_time_s
                             << " s, " << b.contact_time_s << " s");
        CHECK(a.restitution > 0.3);
        CHECK(b.restitution == doctest::Approx(a.restitution).epsilon(1e-3));
        CHECK(b.contact_time_s == doctest::Approx(a.contact_time_s).epsilon(1e-9));
      }
      // Beside the seam (1-3 mm off it, within the contact's reach of the other triangle's edge): the bounce stays
      // vertical, as on the box (a tilted normal from the edge would throw the ball sideways).
      for (double off : {0.001, 0.003}) {
        const double R = bars.mill.radius_m, r = 0.025;
        auto e = make_engine(mesh, test::charge_of({test::ball({0, off, -R + r + 0.0107}, r, 0.5, {0, 0, -2.0})}));
        bool touched = false;
        Eigen::Vector3d v = Eigen::Vector3d::Zero();
        for (int steps = 0; steps < 200000; ++steps) {
          e->step();
          const Frame& f = e->frame();
          const bool touching = f.position_m[0].z() - (-R + r) <= 0 || f.contacts[0] > 0;
          touched = touched || touching;
          if (touched && !touching && f.position_m[0].z() - (-R + r) > 1e-4) {
            v = f.velocity_m_s[0];
            break;
          }
        }
        INFO(enum_name(kind) << ", " << off << " m off the seam: velocity after the bounce " << v.transpose());
        CHECK(v.z() > 0.5);
        CHECK(std::hypot(v.x(), v.y()) < 1e-3 * v.z());
      }
    }
  }

  TEST_CASE("wave liner: crests A above troughs on R, n waves, a closed mesh both engines run") {
    const Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml",
                               {"mill.liner.kind=wave", "mill.liner.wave_count=12", "mill.liner.wave_amplitude_m=0.02", "mill.liner.wave_segments=8"});
    const DrumGeometry g = make_drum_geometry(s);
    REQUIRE(g.mesh);
    CHECK(g.staves.empty());
    CHECK(g.mesh->facets == 12 * 8);
    CHECK(g.mesh->max_radius_m == doctest::Approx(s.mill.radius_m).epsilon(1e-12));
    // The crests' vertices lie at R - A; the chords between them come no closer to the axis.
    CHECK(g.mesh->min_radius_m == doctest::Approx(s.mill.radius_m - 0.02).epsilon(1e-9));
    // Refused: an amplitude above R / 4, and no wave count.
    CHECK_THROWS_AS(load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {"mill.liner.kind=wave", "mill.liner.wave_count=12", "mill.liner.wave_amplitude_m=0.1"}),
                    InputError);
    CHECK_THROWS_AS(load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {"mill.liner.kind=wave", "mill.liner.wave_amplitude_m=0.02"}), InputError);
    for (const char* engine : {"engine.kind=dem", "engine.kind=bullet"}) {
      const Scene ws = test::lab_short({"mill.liner.kind=wave", "mill.liner.wave_count=12", "mill.liner.wave_amplitude_m=0.02", engine,
                                        "run.duration_s=0.6", "run.startup_s=0.3", "run.spinup_s=0.2"});
      const RunOutcome res = run_scene(ws, RunOptions{});
      INFO(engine);
      CHECK_FALSE(res.failed);
      CHECK_FALSE(res.partial);
      CHECK(res.summary.count("escaped") == 0);
      CHECK(res.summary.number("power_W_per_m") > 0);
    }
  }

  TEST_CASE("STL liner: the exported lab liner read back runs like the bars in both engines") {
    const auto dir = std::filesystem::temp_directory_path() / "millsim_test_mesh_liner";
    std::filesystem::create_directories(dir);
    const std::string stl = (dir / "lab_liner.stl").string();
    const Scene bars = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {});
    write_stl_binary(stl, "lab liner", liner_triangles(make_drum_geometry(bars)));
    const Scene mesh = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {"mill.liner.kind=stl", "mill.liner.stl_file=\"" + stl + "\""});
    REQUIRE(mesh.mill.liner.mesh);
    CHECK(mesh.mill.liner.mesh->facets == 36 + 8 * 3);
    // The drum mesh of the VTK files and the LIGGGHTS export is the STL's triangles, as read (float coordinates).
    const std::vector<Triangle> written = liner_triangles(make_drum_geometry(bars));
    const DrumMesh dm = make_drum_mesh(make_drum_geometry(mesh));
    REQUIRE(dm.shell.size() == written.size());
    CHECK(dm.lifters.empty());
    double worst = 0;
    for (size_t k = 0; k < written.size(); ++k)
      worst = std::max({worst, (dm.shell[k].a - written[k].a).norm(), (dm.shell[k].b - written[k].b).norm(), (dm.shell[k].c - written[k].c).norm()});
    CHECK(worst < 1e-6);
    // The charge is built the same (the free radius is the bars' top in both).
    CHECK(build_charge(mesh).particles.size() == build_charge(bars).particles.size());
    // The resolved scene records the file's checksum; a changed file is then refused.
    CHECK(mesh.mill.liner.stl_checksum.size() == 16);
    {  // it is the FNV-1a 64 of the file's bytes, read here independently of the loader
      std::ifstream in(stl, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      REQUIRE(!bytes.empty());
      Fnv1a h;
      h.add(bytes.data(), bytes.size());
      CHECK(mesh.mill.liner.stl_checksum == h.hex());
    }
    CHECK(mesh.resolved_toml.find(mesh.mill.liner.stl_checksum) != std::string::npos);
    CHECK_NOTHROW(load_scene_text(mesh.resolved_toml, "resolved.toml"));
    CHECK_THROWS_WITH_AS(load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml",
                                    {"mill.liner.kind=stl", "mill.liner.stl_file=\"" + stl + "\"", "mill.liner.stl_checksum=\"0123456789abcdef\""}),
                         doctest::Contains("the file changed since the scene recorded it"), InputError);
    // A mesh that does not fit the mill is refused at load, naming the key and the file.
    try {
      load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {"mill.liner.kind=stl", "mill.liner.stl_file=\"" + stl + "\"", "mill.diameter_m=0.4"});
      FAIL("a liner larger than the mill was accepted");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find("mill.liner.stl_file") != std::string::npos);
      CHECK(std::string(e.what()).find("lab_liner.stl") != std::string::npos);
    }
    for (const char* engine : {"engine.kind=dem", "engine.kind=bullet"}) {
      INFO(engine);
      const RunOutcome a = run_scene(test::lab_short({engine}), RunOptions{});
      const RunOutcome b = run_scene(test::lab_short({engine, "mill.liner.kind=stl", "mill.liner.stl_file=\"" + stl + "\""}), RunOptions{});
      REQUIRE_FALSE(a.failed);
      REQUIRE_FALSE(b.failed);
      CHECK(b.summary.count("escaped") == 0);
      const double pa = a.summary.number("power_W_per_m"), pb = b.summary.number("power_W_per_m");
      MESSAGE(std::string(engine) << ": power " << pa << " W/m (bars), " << pb << " W/m (STL)");
      // One second of the lab mill: the same charge on the same surface; within 10 % (the runs part ways chaotically).
      CHECK(pb == doctest::Approx(pa).epsilon(0.10));
    }
    std::filesystem::remove_all(dir);
  }
}

}  // namespace millsim
