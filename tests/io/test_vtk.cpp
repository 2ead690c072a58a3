// The ParaView output (io/vtk_writer.h, observe/frame_writer.h): particle and drum files read back by a
// reader of the VTK XML format written here from the format's description (not from the writer), the
// collection file, the drum posed at a frame's angle, and a short run's files end to end.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

#include "cli_helpers.h"
#include "engine/drum_geometry.h"
#include "engine/drum_mesh.h"
#include "io/frame_file.h"
#include "io/vtk_writer.h"
#include "observe/frame_writer.h"
#include "scene/scene_loader.h"

using namespace millsim;
using namespace millsim::test;
namespace fs = std::filesystem;

namespace {

const std::string kLab = std::string(MILLSIM_SCENES_DIR) + "/lab/lab_mill.toml";

/// The value of attribute `name` in the tag text `tag` ("" when absent).
std::string attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const size_t b = tag.find(key);
  if (b == std::string::npos) return "";
  const size_t s = b + key.size();
  return tag.substr(s, tag.find('"', s) - s);
}

struct VtpArray {
  std::string type;  // Float64, Float32, Int32
  int components = 1;
  std::vector<double> values;  // Float32 and Int32 values are exact in a double
};

/// A PolyData file as read: the VTKFile and Piece attributes and every DataArray as "Section/Name".
struct Vtp {
  std::string vtkfile_tag, piece_tag;
  std::map<std::string, VtpArray> arrays;
  const VtpArray& at(const std::string& key) const {
    const auto it = arrays.find(key);
    if (it == arrays.end()) throw std::runtime_error("no array " + key);
    return it->second;
  }
  long count(const char* what) const { return std::stol(attribute(piece_tag, what)); }
};

/// Reads a VTK XML PolyData file with ascii or appended raw arrays (Float64/Int32, UInt64 or UInt32 headers).
Vtp read_vtp(const std::string& path) {
  const std::string text = slurp(path);
  if (text.empty()) throw std::runtime_error(path + ": empty or missing");
  Vtp v;
  const size_t appended_tag = text.find("<AppendedData");
  const size_t base = appended_tag == std::string::npos ? std::string::npos : text.find('_', appended_tag) + 1;
  const size_t xml_end = appended_tag == std::string::npos ? text.size() : appended_tag;
  std::string section;
  for (size_t p = text.find('<'); p < xml_end; p = text.find('<', p + 1)) {
    const size_t e = text.find('>', p);
    const std::string tag = text.substr(p, e - p + 1);
    if (tag.rfind("<VTKFile", 0) == 0) v.vtkfile_tag = tag;
    if (tag.rfind("<Piece", 0) == 0) v.piece_tag = tag;
    for (const char* s : {"FieldData", "PointData", "CellData", "Points", "Verts", "Polys"})
      if (tag.rfind(std::string("<") + s, 0) == 0 && (tag[1 + std::strlen(s)] == ' ' || tag[1 + std::strlen(s)] == '>')) section = s;
    if (tag.rfind("<DataArray", 0) != 0) continue;
    VtpArray a;
    a.type = attribute(tag, "type");
    if (!attribute(tag, "NumberOfComponents").empty()) a.components = std::stoi(attribute(tag, "NumberOfComponents"));
    const std::string format = attribute(tag, "format");
    if (format == "ascii") {
      const size_t end = text.find("</DataArray>", e);
      std::istringstream in(text.substr(e + 1, end - e - 1));
      for (double x; in >> x;) a.values.push_back(a.type == "Float32" ? double(float(x)) : x);  // text of a float reads as that float
    } else if (format == "appended") {
      const bool wide = attribute(v.vtkfile_tag, "header_type") == "UInt64";
      REQUIRE(attribute(v.vtkfile_tag, "byte_order") == "LittleEndian");  // this test runs on x86 and ARM Linux only
      size_t at = base + std::stoul(attribute(tag, "offset"));
      std::uint64_t bytes = 0;
      std::memcpy(&bytes, text.data() + at, wide ? 8 : 4);
      at += wide ? 8 : 4;
      REQUIRE(at + bytes <= text.size());
      const size_t width = a.type == "Float64" ? 8 : 4;
      for (size_t k = 0; k < bytes / width; ++k) {
        const char* q = text.data() + at + k * width;
        if (a.type == "Float64") {
          double d;
          std::memcpy(&d, q, 8);
          a.values.push_back(d);
        } else if (a.type == "Float32") {
          float x;
          std::memcpy(&x, q, 4);
          a.values.push_back(x);
        } else if (a.type == "Int32") {
          std::int32_t i;
          std::memcpy(&i, q, 4);
          a.values.push_back(i);
        } else {
          throw std::runtime_error("unexpected type " + a.type);
        }
      }
    } else {
      throw std::runtime_error("unexpected format " + format);
    }
    v.arrays[section + "/" + attribute(tag, "Name")] = a;
  }
  return v;
}

/// The <DataSet> entries of a .pvd file: timestep, part, file.
struct PvdEntry {
  double t;
  int part;
  std::string file;
};
std::vector<PvdEntry> read_pvd(const std::string& path) {
  const std::string text = slurp(path);
  std::vector<PvdEntry> out;
  for (size_t p = text.find("<DataSet"); p != std::string::npos; p = text.find("<DataSet", p + 1)) {
    const std::string tag = text.substr(p, text.find('>', p) - p + 1);
    out.push_back({std::stod(attribute(tag, "timestep")), std::stoi(attribute(tag, "part")), attribute(tag, "file")});
  }
  return out;
}

/// A frame of five particles, three balls and two coal, with values that print long in decimal.
Frame test_frame() {
  auto props = std::make_shared<ParticleProps>();
  Frame f;
  f.step = 1234;
  f.time_s = 0.30000000000000004;
  f.drum_angle_rad = 1.0 / 3.0;
  for (int i = 0; i < 5; ++i) {
    props->radius_m.push_back(0.01 + 0.001 * i);
    props->mass_kg.push_back(0.03);
    props->inertia_kg_m2.push_back(1e-6);
    props->species.push_back(i < 3 ? Species::Ball : Species::Coal);
    f.position_m.emplace_back(0.1 * i - 0.2, -std::sqrt(2.0) / 10 * i, 1.0 / (i + 7));
    f.velocity_m_s.emplace_back(-1.0 * i, 0.5, 1e-17 * (i + 1));
    f.omega_rad_s.emplace_back(3.0 * i + 0.25, -std::numbers::pi * i, 100.0 / 3.0);
  }
  props->balls = 3;
  f.props = props;
  return f;
}

/// A double as the file's 32-bit floats hold it.
double f32(double x) { return double(float(x)); }

void check_particles(const Vtp& v, const Frame& f) {
  const size_t n = f.size();
  CHECK(v.count("NumberOfPoints") == long(n));
  CHECK(v.count("NumberOfVerts") == long(n));
  const auto& pos = v.at("Points/position_m");
  const auto& id = v.at("PointData/id");
  const auto& species = v.at("PointData/species");
  const auto& omega = v.at("PointData/omega_rad_s");
  const auto& vel = v.at("PointData/velocity_m_s");
  REQUIRE(pos.values.size() == 3 * n);
  REQUIRE(id.values.size() == n);
  REQUIRE(species.values.size() == n);
  REQUIRE(omega.values.size() == 3 * n);
  REQUIRE(vel.values.size() == 3 * n);
  CHECK(id.type == "Int32");
  CHECK(species.type == "Int32");
  CHECK(pos.type == "Float32");
  CHECK(omega.components == 3);
  for (size_t i = 0; i < n; ++i) {
    CHECK(id.values[i] == double(i));
    CHECK(species.values[i] == (f.props->species[i] == Species::Ball ? 0.0 : 1.0));
    CHECK(v.at("PointData/radius_m").values[i] == f32(f.props->radius_m[i]));
    CHECK(v.at("PointData/speed_m_s").values[i] == f32(f.velocity_m_s[i].norm()));
    CHECK(v.at("Verts/connectivity").values[i] == double(i));
    CHECK(v.at("Verts/offsets").values[i] == double(i + 1));
    for (int c = 0; c < 3; ++c) {
      CHECK(pos.values[3 * i + c] == f32(f.position_m[i][c]));  // both encodings keep every bit of the float
      CHECK(vel.values[3 * i + c] == f32(f.velocity_m_s[i][c]));
      CHECK(omega.values[3 * i + c] == f32(f.omega_rad_s[i][c]));
    }
  }
  CHECK(v.at("FieldData/TimeValue").values == std::vector<double>{f.time_s});  // exact: Float64
  CHECK(v.at("FieldData/drum_angle_rad").values == std::vector<double>{f.drum_angle_rad});
}

/// The four corners of a lifter's top face at drum angle phi, from the geometry's own box pose.
std::vector<Eigen::Vector3d> lifter_top_corners(const DrumBox& b, double phi) {
  const Eigen::Matrix3d r = DrumGeometry::box_rotation(b, phi);
  const Eigen::Vector3d c = DrumGeometry::box_center(b, phi) - b.half_radial_m * r.col(2);
  std::vector<Eigen::Vector3d> out;
  for (double sa : {-1.0, 1.0})
    for (double st : {-1.0, 1.0}) out.push_back(c + sa * b.half_axial_m * r.col(0) + st * b.half_tangential_m * r.col(1));
  return out;
}

double distance_to_nearest(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& set) {
  double d = 1e300;
  for (const auto& q : set) d = std::min(d, (p - q).norm());
  return d;
}

}  // namespace

TEST_SUITE("vtk") {
  TEST_CASE("vtk particles: binary and ascii files read back with ids, species, positions, velocity and omega, every float bit") {
    const std::string dir = temp_dir("vtk_particles");
    fs::create_directories(dir);
    const Frame f = test_frame();
    write_particles_vtp(dir + "/b.vtp", f, VtkEncoding::Binary);
    write_particles_vtp(dir + "/a.vtp", f, VtkEncoding::Ascii);
    const Vtp b = read_vtp(dir + "/b.vtp"), a = read_vtp(dir + "/a.vtp");
    CHECK(attribute(b.vtkfile_tag, "type") == "PolyData");
    CHECK(slurp(dir + "/b.vtp").find("format=\"ascii\"") == std::string::npos);
    CHECK(slurp(dir + "/a.vtp").find("<AppendedData") == std::string::npos);
    {
      INFO("binary");
      check_particles(b, f);
    }
    {
      INFO("ascii");
      check_particles(a, f);
    }
    // The header names the species codes for whoever opens the file.
    CHECK(slurp(dir + "/b.vtp").find("species: 0 = ball, 1 = coal") != std::string::npos);
    fs::remove_all(dir);
  }

  TEST_CASE("vtk drum: the mesh posed at phi is the angle-0 mesh turned with the drum, and its file holds it") {
    const Scene s = load_scene(kLab);
    const DrumGeometry g = make_drum_geometry(s);
    const DrumMesh m0 = make_drum_mesh(g);
    const double phi = 0.7;  // rad, in the direction of rotation
    const DrumMesh m = posed(m0, phi);
    REQUIRE(m.lifters.size() == m0.lifters.size());
    // The first lifter's top face is its first two triangles (drum_mesh.cpp): every vertex is a corner of
    // the top face of the box the engines pose at phi, and is not at angle 0 (the angle matters).
    for (int k = 0; k < 2; ++k)
      for (const Eigen::Vector3d* p : {&m.lifters[k].a, &m.lifters[k].b, &m.lifters[k].c}) {
        CHECK(distance_to_nearest(*p, lifter_top_corners(g.lifters[0], phi)) < 1e-12);
        CHECK(distance_to_nearest(*p, lifter_top_corners(g.lifters[0], 0.0)) > 1e-3);
      }
    // A vertex turns about the axis (x): its x and distance from the axis stay, its angle advances.
    const Eigen::Vector3d p0 = m0.shell[0].a, p = m.shell[0].a;
    CHECK(p.x() == doctest::Approx(p0.x()));
    CHECK(std::hypot(p.y(), p.z()) == doctest::Approx(std::hypot(p0.y(), p0.z())));
    CHECK(m.shell[0].normal().dot(drum_rotation(phi) * m0.shell[0].normal()) == doctest::Approx(1.0));

    const std::string dir = temp_dir("vtk_drum");
    fs::create_directories(dir);
    write_drum_vtp(dir + "/d.vtp", m0, 0.5, phi, VtkEncoding::Binary);
    const Vtp d = read_vtp(dir + "/d.vtp");
    const size_t tris = m.shell.size() + m.lifters.size() + m.end_walls.size();
    CHECK(d.count("NumberOfPolys") == long(tris));
    CHECK(d.count("NumberOfPoints") < long(3 * tris));  // triangles share their common corners
    const auto& wall = d.at("CellData/wall").values;
    REQUIRE(wall.size() == tris);
    CHECK(std::count(wall.begin(), wall.end(), 0.0) == long(m.shell.size()));
    CHECK(std::count(wall.begin(), wall.end(), 1.0) == long(m.lifters.size()));
    CHECK(std::count(wall.begin(), wall.end(), 2.0) == long(m.end_walls.size()));
    // Cell c is triangle c of shell, lifters, end walls in turn, its corners those of the posed mesh.
    const auto& pts = d.at("Points/position_m").values;
    const auto& conn = d.at("Polys/connectivity").values;
    const auto& offsets = d.at("Polys/offsets").values;
    REQUIRE(offsets.size() == tris);
    std::vector<const Triangle*> all;
    for (const auto* part : {&m.shell, &m.lifters, &m.end_walls})
      for (const auto& t : *part) all.push_back(&t);
    for (size_t c = 0; c < tris; ++c) {
      REQUIRE(offsets[c] == double(3 * (c + 1)));
      for (int j = 0; j < 3; ++j) {
        const size_t q = size_t(conn[3 * c + j]);
        REQUIRE(3 * q + 2 < pts.size());
        const Eigen::Vector3d& want = j == 0 ? all[c]->a : j == 1 ? all[c]->b : all[c]->c;
        CHECK(Eigen::Vector3d(pts[3 * q], pts[3 * q + 1], pts[3 * q + 2]) == want.cast<float>().cast<double>());
      }
    }
    CHECK(d.at("FieldData/drum_angle_rad").values == std::vector<double>{phi});
    fs::remove_all(dir);
  }

  TEST_CASE("vtk frames.pvd: every frame the writer wrote, particles and drum, by time in order, a partial run's too") {
    const std::string dir = temp_dir("vtk_pvd");
    const Scene s = load_scene(kLab, {"outputs.frames_every_s=0.05"});
    const DrumGeometry g = make_drum_geometry(s);
    const RunContext ctx{s, g, EngineInfo{"test", "float64", 1, 0.01, "scene", ""}, dir, nullptr};
    Frame f = test_frame();
    f.time_s = -0.2;
    f.drum_angle_rad = 0;
    FrameWriter w;
    w.begin(ctx, f);
    std::vector<double> expected{-0.2};
    for (int step = 1; step <= 23; ++step) {  // to t = 0.03 s: frames at -0.2, -0.15, ..., 0
      f.time_s = -0.2 + 0.01 * step;
      f.drum_angle_rad = std::max(0.0, f.time_s) * 5;
      w.observe(f);
      if (step % 5 == 0) expected.push_back(f.time_s);
    }
    Measurements j;
    w.finish(j, true);
    CHECK(j.count("frames_written") == long(expected.size()));
    const std::vector<PvdEntry> e = read_pvd(dir + "/frames/frames.pvd");
    REQUIRE(e.size() == 2 * expected.size());
    for (size_t k = 0; k < expected.size(); ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "%06zu.vtp", k);
      CHECK(e[2 * k].t == expected[k]);
      CHECK(e[2 * k + 1].t == expected[k]);
      CHECK(e[2 * k].part == 0);
      CHECK(e[2 * k + 1].part == 1);
      CHECK(e[2 * k].file == std::string("frame_") + name);
      CHECK(e[2 * k + 1].file == std::string("drum_") + name);
      CHECK(read_vtp(dir + "/frames/" + e[2 * k].file).at("FieldData/TimeValue").values[0] == expected[k]);
      CHECK(fs::exists(dir + "/frames/" + e[2 * k + 1].file));
    }
    fs::remove_all(dir);
  }

  TEST_CASE("vtk end to end: a short run's frames.pvd names loadable particle and drum files matching its .msf frames") {
    const std::string dir = temp_dir("vtk_run");
    Result r = run("run " + kLab +
                   " --set run.settle_s=0.2 --set run.duration_s=0.2 --set run.startup_s=0.1 --set run.spinup_s=0.1"
                   " --set outputs.frames_every_s=0.1 --quiet --out " +
                   dir);
    INFO(r.output);
    REQUIRE(r.status == 0);
    const nlohmann::json summary = nlohmann::json::parse(slurp(dir + "/summary.json"));
    const std::vector<PvdEntry> e = read_pvd(dir + "/frames/frames.pvd");
    const long frames = summary["frames_written"].get<long>();
    CHECK(frames >= 4);  // t = -0.2, -0.1, 0, 0.1 s and perhaps 0.2 s
    REQUIRE(long(e.size()) == 2 * frames);
    for (size_t k = 0; k + 1 < e.size(); ++k) CHECK(e[k].t <= e[k + 1].t);
    for (size_t k = 0; k < e.size(); k += 2) {
      const std::string stem = e[k].file.substr(0, e[k].file.size() - 4);
      const StoredFrame msf = read_frame_binary(dir + "/frames/" + stem + ".msf");
      CHECK(e[k].t == msf.frame.time_s);
      const Vtp p = read_vtp(dir + "/frames/" + e[k].file);
      check_particles(p, msf.frame);
      const Vtp d = read_vtp(dir + "/frames/" + e[k + 1].file);
      CHECK(d.at("FieldData/drum_angle_rad").values[0] == msf.frame.drum_angle_rad);
      CHECK(d.count("NumberOfPolys") > 100);
    }
    // The ParaView files replace the legacy .vtk ones.
    for (const auto& f : fs::directory_iterator(dir + "/frames")) CHECK(f.path().extension() != ".vtk");
    fs::remove_all(dir);
  }
}
