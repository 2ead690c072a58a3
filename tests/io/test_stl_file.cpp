// STL files (io/stl_file.h): binary and ASCII read back as written, the two forms told apart by content (a binary
// header that begins with "solid" too), the unit applied, and every kind of bad file refused with its name and the
// line or triangle at fault. The binary layout is checked byte by byte against the format's description.
#include <doctest/doctest.h>

#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>

#include "engine/drum_mesh.h"
#include "engine/liner_mesh.h"
#include "io/stl_file.h"
#include "util/error.h"

using namespace millsim;
namespace fs = std::filesystem;

namespace {

/// A fresh folder under the temporary directory, removed with its files at the end of the test.
struct TempDir {
  fs::path dir;
  explicit TempDir(const std::string& name) {
    dir = fs::temp_directory_path() / ("millsim_test_stl_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string file(const std::string& name) const { return (dir / name).string(); }
};

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  REQUIRE(out.good());
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Some triangles of unround coordinates, of both signs and a range of sizes (m).
std::vector<Triangle> sample() {
  std::vector<Triangle> out;
  for (int i = 0; i < 7; ++i) {
    const double a = 0.37 * i + 0.1, r = 0.3 + 0.11 * i;
    out.push_back(Triangle{{-0.25 + 0.013 * i, r * std::cos(a), r * std::sin(a)},
                           {0.25, r * std::cos(a + 0.2), -r * std::sin(a + 0.2)},
                           {1e-3 * i, -0.0123 * i, 1.5e-4 + 2.0 * i}});
  }
  return out;
}

/// Whether two meshes agree to `rel` of each coordinate (plus `rel` m: coordinates near zero).
void check_same(const std::vector<Triangle>& got, const std::vector<Triangle>& want, double rel) {
  REQUIRE(got.size() == want.size());
  for (std::size_t t = 0; t < got.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& g = k == 0 ? got[t].a : k == 1 ? got[t].b : got[t].c;
      const Eigen::Vector3d& w = k == 0 ? want[t].a : k == 1 ? want[t].b : want[t].c;
      for (int i = 0; i < 3; ++i) CHECK(std::abs(g[i] - w[i]) <= rel * (std::abs(w[i]) + 1));
    }
}

void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(char((v >> (8 * i)) & 0xff));
}
void put_f32(std::string& s, float v) { put_u32(s, std::bit_cast<std::uint32_t>(v)); }
float get_f32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= std::uint32_t(static_cast<unsigned char>(s[at + std::size_t(i)])) << (8 * i);
  return std::bit_cast<float>(v);
}

/// A binary STL made here from the format's description: the 80-byte header, the count, 50-byte records.
std::string binary_stl(const std::string& header, const std::vector<Triangle>& tris) {
  std::string s = header.substr(0, 80);
  s.resize(80, ' ');
  put_u32(s, std::uint32_t(tris.size()));
  for (const auto& t : tris) {
    for (int i = 0; i < 3; ++i) put_f32(s, 0);  // normal: not used by the reader
    for (const Eigen::Vector3d* v : {&t.a, &t.b, &t.c})
      for (int i = 0; i < 3; ++i) put_f32(s, float((*v)[i]));
    s += std::string(2, '\0');
  }
  return s;
}

/// The message read_stl refuses with ("" when it reads the file).
std::string refusal(const std::string& path, double unit_m = 1, std::size_t max_triangles = 1000) {
  try {
    read_stl(path, unit_m, max_triangles);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

const char* const kTwoFacets =
    "solid two\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1 0 0\n"
    "      vertex 0 1 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 1 0 0\n"
    "      vertex 1 1 0\n"
    "      vertex 0 1 0\n"
    "    endloop\n"
    "  endfacet\n"
    "endsolid two\n";

/// kTwoFacets with the text `from` (first occurrence) replaced by `to`.
std::string two_facets_with(const std::string& from, const std::string& to) {
  std::string s = kTwoFacets;
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

}  // namespace

TEST_SUITE("stl") {
  TEST_CASE("a binary STL is written as the format says and read back to float precision") {
    TempDir d("binary");
    const auto tris = sample();
    const std::string path = d.file("mesh.stl");
    write_stl_binary(path, "sample mesh", tris);
    const std::string bytes = read_bytes(path);
    REQUIRE(bytes.size() == 84 + 50 * tris.size());
    CHECK(bytes.rfind("solid", 0) != 0);  // naive readers take a "solid" header for ASCII
    CHECK(contains(bytes.substr(0, 80), "sample mesh"));
    CHECK(static_cast<unsigned char>(bytes[80]) == tris.size());
    CHECK(bytes.substr(81, 3) == std::string(3, '\0'));
    for (std::size_t t = 0; t < tris.size(); ++t) {
      const std::size_t at = 84 + 50 * t;
      const Eigen::Vector3d n = tris[t].normal();
      for (int i = 0; i < 3; ++i) CHECK(get_f32(bytes, at + 4 * std::size_t(i)) == doctest::Approx(n[i]).epsilon(1e-6));
      CHECK(get_f32(bytes, at + 12) == float(tris[t].a.x()));
      CHECK(get_f32(bytes, at + 44) == float(tris[t].c.z()));
      CHECK(bytes.substr(at + 48, 2) == std::string(2, '\0'));
    }
    check_same(read_stl(path, 1, 1000), tris, 1e-6);
    int files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(d.dir)) ++files;
    CHECK(files == 1);  // no temporary left beside it
  }

  TEST_CASE("an ASCII STL as millsim writes it is read back") {
    TempDir d("ascii");
    const auto tris = sample();
    const std::string path = d.file("mesh.stl");
    write_stl(path, "sample", tris);
    check_same(read_stl(path, 1, 1000), tris, 1e-8);  // %.9g
  }

  TEST_CASE("ASCII as other tools write it: any white space and line ends, upper case, signs, several solids") {
    TempDir d("ascii_forms");
    const std::string path = d.file("cad.stl");
    write_bytes(path,
                "  \r\nSOLID Part1 exported by CAD\r\n"
                "FACET NORMAL 0.0 0.0 -1.0\r\n\tOUTER LOOP\r\n\t\tVERTEX +1.5e+0 -2 3.25\r\n\t\tVERTEX 4 5 6\r\n\t\tVERTEX 7 8 9.5E-1\r\n"
                "\tENDLOOP\r\nENDFACET\r\nENDSOLID Part1\r\n"
                "solid\nfacet normal 0 0 0 outer loop vertex 1 1 1 vertex 2 2 2 vertex 3 3 4 endloop endfacet endsolid\n");
    const auto t = read_stl(path, 1, 10);
    REQUIRE(t.size() == 2);
    CHECK(t[0].a == Eigen::Vector3d(1.5, -2, 3.25));
    CHECK(t[0].b == Eigen::Vector3d(4, 5, 6));
    CHECK(t[0].c == Eigen::Vector3d(7, 8, 0.95));
    CHECK(t[1].c == Eigen::Vector3d(3, 3, 4));
  }

  TEST_CASE("a binary STL whose header begins with 'solid' is read as binary") {
    TempDir d("solid_header");
    const auto tris = sample();
    const std::string path = d.file("cad.stl");
    write_bytes(path, binary_stl("solid part exported as binary", tris));
    check_same(read_stl(path, 1, 1000), tris, 1e-6);
    // Truncated, the same file is refused as a truncated binary, not parsed as broken ASCII.
    write_bytes(path, binary_stl("solid part exported as binary", tris).substr(0, 84 + 50 * 3 + 20));
    const std::string e = refusal(path);
    CHECK(contains(e, path + ": truncated or not an STL: as binary STL its header says 7 triangles (434 bytes) but the file has 254 bytes"));
  }

  TEST_CASE("the unit scales every coordinate") {
    TempDir d("unit");
    const std::vector<Triangle> mm{Triangle{{1000, 250, -500}, {0, 1, 2}, {3, 4, 5}}};
    const std::string bin = d.file("mm_binary.stl"), text = d.file("mm_ascii.stl");
    write_bytes(bin, binary_stl("mm", mm));
    write_stl(text, "mm", mm);
    for (const std::string& p : {bin, text}) {
      const auto t = read_stl(p, 0.001, 10);
      REQUIRE(t.size() == 1);
      CHECK(t[0].a.x() == doctest::Approx(1.0).epsilon(1e-12));
      CHECK(t[0].a.y() == doctest::Approx(0.25).epsilon(1e-12));
      CHECK(t[0].a.z() == doctest::Approx(-0.5).epsilon(1e-12));
      CHECK(t[0].c.z() == doctest::Approx(0.005).epsilon(1e-7));
    }
    CHECK(contains(refusal(bin, 0), bin + ": unit 0 m per file unit; allowed: a finite length > 0"));
    CHECK(contains(refusal(bin, -1), "unit -1 m per file unit"));
    CHECK(contains(refusal(bin, std::numeric_limits<double>::infinity()), "unit inf m"));
    CHECK(contains(refusal(bin, std::nan("")), "unit nan m"));
  }

  TEST_CASE("a truncated binary STL is refused") {
    TempDir d("truncated");
    const auto tris = sample();
    const std::string path = d.file("cut.stl");
    write_stl_binary(path, "cut", tris);
    const std::string whole = read_bytes(path);
    write_bytes(path, whole.substr(0, whole.size() - 10));
    CHECK(contains(refusal(path),
                   path + ": truncated or not an STL: as binary STL its header says 7 triangles (434 bytes) but the file has 424 bytes"));
    write_bytes(path, whole.substr(0, 50));
    CHECK(contains(refusal(path), path + ": 50 bytes that are neither ASCII STL"));
    write_bytes(path, whole + "x");  // one byte too many is not the binary form either
    CHECK(contains(refusal(path), "truncated or not an STL"));
  }

  TEST_CASE("malformed ASCII is refused with its line") {
    TempDir d("malformed");
    const std::string path = d.file("bad.stl");
    write_bytes(path, two_facets_with("      vertex 1 1 0", "      vertx 1 1 0"));
    CHECK(contains(refusal(path), path + ":12: expected 'vertex x y z', found 'vertx'; allowed: an ASCII STL"));
    write_bytes(path, two_facets_with("vertex 1 0 0\n      vertex 1 1 0", "vertex 1 0 0\n      vertex 1 1.0.0 0"));
    CHECK(contains(refusal(path), path + ":12: expected 'vertex x y z', found '1.0.0' where a number belongs"));
    write_bytes(path, two_facets_with("      vertex 0 1 0\n    endloop", "      vertex 0 1 0\n      vertex 0 2 0\n    endloop"));
    CHECK(contains(refusal(path), path + ":7: expected 'endloop' (an STL facet is a triangle: three vertices), found 'vertex'"));
    write_bytes(path, two_facets_with("  facet normal 0 0 1\n    outer loop\n      vertex 1 0 0",  // the second facet's normal
                                      "  facet normal 0 0\n    outer loop\n      vertex 1 0 0"));
    CHECK(contains(refusal(path), path + ":10: expected 'facet normal nx ny nz', found 'outer'"));
    write_bytes(path, two_facets_with("endsolid two\n", ""));
    CHECK(contains(refusal(path), path + ":15: the file ends before 'endsolid'"));
    write_bytes(path, std::string(kTwoFacets).substr(0, std::string(kTwoFacets).find("vertex 0 0 0")));  // cut after the first 'outer loop'
    CHECK(contains(refusal(path), path + ":3: the file ends where 'vertex x y z' was expected"));
    write_bytes(path, std::string(kTwoFacets).substr(0, std::string(kTwoFacets).find("dfacet")));  // cut inside a word
    CHECK(contains(refusal(path), path + ":8: expected 'endfacet', found 'en'"));
    write_bytes(path, std::string(kTwoFacets) + "garbage\n");
    CHECK(contains(refusal(path), path + ":17: expected 'solid NAME' or the end of the file after 'endsolid', found 'garbage'"));
    write_bytes(path, "hello, this is not an STL at all, but it is long enough to be taken for a binary header maybe\n");
    CHECK(contains(refusal(path), "truncated or not an STL"));
  }

  TEST_CASE("a non-finite coordinate is refused with its triangle") {
    TempDir d("nan");
    const std::string path = d.file("nan.stl");
    write_bytes(path, two_facets_with("vertex 1 1 0", "vertex 1 nan 0"));
    CHECK(contains(refusal(path), path + ":12: triangle 2: a coordinate is not finite (nan m after the unit)"));
    write_bytes(path, two_facets_with("vertex 1 1 0", "vertex 1 1 1e999"));
    CHECK(contains(refusal(path), path + ":12: triangle 2: the coordinate '1e999' is out of the range of numbers"));
    write_bytes(path, two_facets_with("vertex 1 1 0", "vertex 1 1 1e300"));
    CHECK(contains(refusal(path, 1e10), path + ":12: triangle 2: a coordinate is not finite (inf m after the unit)"));
    auto tris = sample();
    tris[2].b.y() = std::numeric_limits<double>::quiet_NaN();
    write_bytes(path, binary_stl("with a nan", tris));
    CHECK(contains(refusal(path), path + ": triangle 3: a coordinate is not finite"));
    tris[2].b.y() = std::numeric_limits<double>::infinity();
    write_bytes(path, binary_stl("with an inf", tris));
    CHECK(contains(refusal(path), path + ": triangle 3: a coordinate is not finite (inf"));
  }

  TEST_CASE("an empty file, a missing file and files of no triangle are refused") {
    TempDir d("empty");
    const std::string path = d.file("empty.stl");
    write_bytes(path, "");
    CHECK(contains(refusal(path), path + ": is empty; allowed: an ASCII or binary STL file of 1 to 1000 triangles"));
    const std::string missing = d.file("missing.stl");
    CHECK(contains(refusal(missing), missing + ": cannot be read (No such file or directory)"));
    CHECK(contains(refusal(d.dir.string()), "is a directory"));
    write_bytes(path, "solid nothing\nendsolid nothing\n");
    CHECK(contains(refusal(path), path + ": an ASCII STL that holds no triangle"));
    write_bytes(path, binary_stl("nothing", {}));
    CHECK(contains(refusal(path), path + ": a binary STL that holds no triangle"));
  }

  TEST_CASE("more triangles than the limit are refused in either form") {
    TempDir d("limit");
    const auto tris = sample();
    const std::string bin = d.file("seven.stl"), text = d.file("seven_ascii.stl");
    write_stl_binary(bin, "seven", tris);
    write_stl(text, "seven", tris);
    CHECK(contains(refusal(bin, 1, 6), bin + ": holds 7 triangles; allowed: at most 6"));
    CHECK(contains(refusal(text, 1, 6), text + ":44: holds more than 6 triangles; allowed: at most 6"));  // the 7th facet's line
    CHECK(refusal(bin, 1, 7) == "");
    CHECK(refusal(text, 1, 7) == "");
  }

  TEST_CASE("a tube through a binary STL makes the liner mesh it was") {
    // 24 sides of radius 0.6 m from x = -0.3 to +0.3 m, wound inwards; float rounding must not split a side's two
    // triangles into two facets nor keep their corners from welding.
    const int n = 24;
    const double R = 0.6;
    std::vector<Triangle> soup;
    for (int i = 0; i < n; ++i) {
      const double a0 = 2 * std::numbers::pi * i / n, a1 = 2 * std::numbers::pi * (i + 1) / n;
      const Eigen::Vector3d a(-0.3, R * std::cos(a0), R * std::sin(a0)), b(0.3, a.y(), a.z()), c(0.3, R * std::cos(a1), R * std::sin(a1)),
          dd(-0.3, c.y(), c.z());
      soup.push_back(Triangle{a, b, c});
      soup.push_back(Triangle{a, c, dd});
    }
    TempDir d("tube");
    const std::string path = d.file("tube.stl");
    write_stl_binary(path, "tube", soup);
    LinerMeshLimits lim;
    lim.half_length_m = 0.3;
    lim.max_radius_m = R * (1 + 1e-6);  // float rounds 0.6 up to 0.600000024
    const LinerMesh m = make_liner_mesh(read_stl(path, 1, lim.max_triangles), lim, path);
    CHECK(m.vertices.size() == 2 * n);
    CHECK(m.facets == n);
    CHECK(m.min_radius_m == doctest::Approx(R * std::cos(std::numbers::pi / n)).epsilon(1e-6));
  }
}
