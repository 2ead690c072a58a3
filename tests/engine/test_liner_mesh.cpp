// The mesh liner's checks and topology (engine/liner_mesh.h): an open tube (a regular polygon extruded along x,
// wound inwards) passes with the facets, neighbours and radii worked out by hand here; one mutation per check is
// refused naming the triangle at fault; tubes with a lifter bar and a triangular lifter count their facets and
// find the radius at a face's middle and at a corner.
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "engine/liner_mesh.h"
#include "util/error.h"

using namespace millsim;

namespace {

using Profile = std::vector<Eigen::Vector2d>;  // (y, z) corners, counter-clockwise seen from +x. m

/// A regular N-gon of corner radius R, counter-clockwise, the first corner at angle 0.
Profile polygon(int n, double radius_m) {
  Profile p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    p.emplace_back(radius_m * std::cos(a), radius_m * std::sin(a));
  }
  return p;
}

/// Each side P -> Q of a counter-clockwise profile as a rectangle from x0 to x1, two triangles
/// (x0,P)(x1,P)(x1,Q) and (x0,P)(x1,Q)(x0,Q): their normal (x1 - x0) e_x x (Q - P) is the side's left normal,
/// which for a counter-clockwise profile points inwards. Side i is triangles 2i and 2i + 1.
std::vector<Triangle> extrude(const Profile& p, double x0, double x1) {
  std::vector<Triangle> out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d& P = p[i];
    const Eigen::Vector2d& Q = p[(i + 1) % p.size()];
    const Eigen::Vector3d a(x0, P.x(), P.y()), b(x1, P.x(), P.y()), c(x1, Q.x(), Q.y()), d(x0, Q.x(), Q.y());
    out.push_back(Triangle{a, b, c});
    out.push_back(Triangle{a, c, d});
  }
  return out;
}

constexpr int kSides = 12;
constexpr double kRadius = 0.5;       // m
constexpr double kHalfLength = 0.25;  // m
constexpr double kOverhang = 0.01;    // the tube's ends beyond the end walls. m

std::vector<Triangle> tube() { return extrude(polygon(kSides, kRadius), -kHalfLength - kOverhang, kHalfLength + kOverhang); }

LinerMeshLimits limits() {
  LinerMeshLimits l;
  l.half_length_m = kHalfLength;
  l.max_radius_m = kRadius * 1.001;
  return l;
}

/// The message make_liner_mesh refuses with ("" when it accepts).
std::string refusal(const std::vector<Triangle>& soup, const LinerMeshLimits& l = limits()) {
  try {
    make_liner_mesh(soup, l, "liner.stl");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// The profile with a bar cut into side `side` (from 30 % to 70 % of it), `height_m` high towards the axis.
Profile with_bar(Profile p, std::size_t side, double height_m) {
  const Eigen::Vector2d P = p[side], Q = p[(side + 1) % p.size()];
  const Eigen::Vector2d t = Q - P, in = Eigen::Vector2d(-t.y(), t.x()).normalized();  // left normal: inwards
  const Eigen::Vector2d A = P + 0.3 * t, B = P + 0.7 * t;
  p.insert(p.begin() + std::ptrdiff_t(side) + 1, {A, A + height_m * in, B + height_m * in, B});
  return p;
}

/// The profile with a triangular lifter on side `side`: from 30 % to 70 % of it, its tip over the middle.
Profile with_ridge(Profile p, std::size_t side, double height_m) {
  const Eigen::Vector2d P = p[side], Q = p[(side + 1) % p.size()];
  const Eigen::Vector2d t = Q - P, in = Eigen::Vector2d(-t.y(), t.x()).normalized();
  p.insert(p.begin() + std::ptrdiff_t(side) + 1, {P + 0.3 * t, P + 0.5 * t + height_m * in, P + 0.7 * t});
  return p;
}

/// Every structural promise of the header that does not depend on the shape.
void check_topology(const LinerMesh& m) {
  const std::size_t T = m.triangles.size(), V = m.vertices.size();
  REQUIRE(m.normals.size() == T);
  REQUIRE(m.neighbour.size() == T);
  REQUIRE(m.facet_of.size() == T);
  for (std::size_t t = 0; t < T; ++t) {
    CHECK(m.normals[t].norm() == doctest::Approx(1).epsilon(1e-14));
    for (std::size_t k = 0; k < 3; ++k) {
      const std::int32_t u = m.neighbour[t][k];
      if (u < 0) continue;
      // Symmetric, and the neighbour runs the shared edge the other way.
      const std::int32_t from = m.triangles[t][k], to = m.triangles[t][(k + 1) % 3];
      int back = 0;
      const auto& other = m.triangles[std::size_t(u)];
      for (std::size_t j = 0; j < 3; ++j)
        if (m.neighbour[std::size_t(u)][j] == std::int32_t(t) && other[j] == to && other[(j + 1) % 3] == from) ++back;
      CHECK(back == 1);
    }
  }
  REQUIRE(m.facet_start.size() == std::size_t(m.facets) + 1);
  CHECK(m.facet_start.front() == 0);
  CHECK(std::size_t(m.facet_start.back()) == T);
  REQUIRE(m.facet_triangles.size() == T);
  std::int32_t first_seen = -1;
  for (std::int32_t f = 0; f < m.facets; ++f) {
    const auto b = m.facet_triangles.begin() + m.facet_start[std::size_t(f)], e = m.facet_triangles.begin() + m.facet_start[std::size_t(f) + 1];
    REQUIRE(b < e);
    CHECK(std::is_sorted(b, e));
    CHECK(std::adjacent_find(b, e) == e);
    for (auto it = b; it != e; ++it) CHECK(m.facet_of[std::size_t(*it)] == f);
    CHECK(*b > first_seen);  // numbered in order of their first triangle
    first_seen = *b;
  }
  REQUIRE(m.vertex_start.size() == V + 1);
  CHECK(std::size_t(m.vertex_start.back()) == m.vertex_facets.size());
  for (std::size_t v = 0; v < V; ++v) {
    std::set<std::int32_t> expected;
    for (std::size_t t = 0; t < T; ++t)
      for (const std::int32_t c : m.triangles[t])
        if (std::size_t(c) == v) expected.insert(m.facet_of[t]);
    const std::vector<std::int32_t> got(m.vertex_facets.begin() + m.vertex_start[v], m.vertex_facets.begin() + m.vertex_start[v + 1]);
    CHECK(got == std::vector<std::int32_t>(expected.begin(), expected.end()));
  }
}

}  // namespace

TEST_SUITE("liner_mesh") {
  TEST_CASE("an open tube wound inwards passes: one facet per side, symmetric neighbours, the apothem as its smallest radius") {
    const auto soup = tube();
    const LinerMesh m = make_liner_mesh(soup, limits(), "tube");
    CHECK(m.triangles.size() == 2 * kSides);
    CHECK(m.vertices.size() == 2 * kSides);  // welded: six corners per side, two profile corners at two ends
    CHECK(m.facets == kSides);
    for (int i = 0; i < kSides; ++i) {
      CHECK(m.facet_of[std::size_t(2 * i)] == i);
      CHECK(m.facet_of[std::size_t(2 * i + 1)] == i);
      CHECK(m.facet_start[std::size_t(i)] == 2 * i);
    }
    int open = 0;
    for (const auto& n : m.neighbour) open += int(std::count(n.begin(), n.end(), -1));
    CHECK(open == 2 * kSides);  // each side's edge at either end
    // Side 0's first triangle (x0,P0)(x1,P0)(x1,P1): its edge 1 is at the end x1, edge 2 the diagonal to triangle 1,
    // edge 0 along P0 to the last side's second triangle.
    CHECK(m.neighbour[0][0] == 2 * kSides - 1);
    CHECK(m.neighbour[0][1] == -1);
    CHECK(m.neighbour[0][2] == 1);
    for (std::size_t v = 0; v < m.vertices.size(); ++v) CHECK(m.vertex_start[v + 1] - m.vertex_start[v] == 2);  // the two sides at a corner
    check_topology(m);
    const double apothem = kRadius * std::cos(std::numbers::pi / kSides);
    CHECK(std::abs(m.min_radius_m - apothem) <= 1e-12 * apothem);
    CHECK(m.max_radius_m == doctest::Approx(kRadius).epsilon(1e-14));
    CHECK(m.x_min_m == -kHalfLength - kOverhang);
    CHECK(m.x_max_m == kHalfLength + kOverhang);
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const Eigen::Vector3d c = (soup[t].a + soup[t].b + soup[t].c) / 3;
      CHECK(m.normals[t].dot(Eigen::Vector3d(0, c.y(), c.z()).normalized()) < -0.99);  // into the drum
    }
    const auto back = m.soup();
    REQUIRE(back.size() == soup.size());
    for (std::size_t t = 0; t < soup.size(); ++t) {
      CHECK(back[t].a == soup[t].a);
      CHECK(back[t].b == soup[t].b);
      CHECK(back[t].c == soup[t].c);
    }
  }

  TEST_CASE("a tube exactly as long as the slice passes, and one a rounding short of it too") {
    CHECK(refusal(extrude(polygon(kSides, kRadius), -kHalfLength, kHalfLength)) == "");
    CHECK(refusal(extrude(polygon(kSides, kRadius), -kHalfLength * (1 - 1e-13), kHalfLength * (1 - 1e-13))) == "");
  }

  TEST_CASE("welding joins the copies of a corner within 1e-9 of the mesh's size, not farther ones") {
    const double size = std::sqrt(std::pow(2 * (kHalfLength + kOverhang), 2) + 2 * std::pow(2 * kRadius, 2));  // about: the box's diagonal
    auto near = tube();
    near[5].b.y() += 1e-11 * size;
    const LinerMesh m = make_liner_mesh(near, limits(), "tube");
    CHECK(m.vertices.size() == 2 * kSides);
    CHECK(m.facets == kSides);
    // 1e-7 of the size: two vertices, so triangle 6's edges no longer meet triangles 5 and 7; 5 is the first open one.
    auto far = tube();
    far[5].b.y() += 1e-7 * size;
    const std::string e = refusal(far);
    CHECK(contains(e, "liner.stl: triangle 5: not closed"));
    CHECK(contains(e, "of triangle 5 is open and not at the mesh's axial ends"));
  }

  TEST_CASE("a degenerate triangle is refused by its number") {
    auto flat = tube();
    flat[2].c = 0.5 * (flat[2].a + flat[2].b);  // on its edge a b: no area
    const std::string e = refusal(flat);
    CHECK(contains(e, "liner.stl: triangle 3: degenerate"));
    CHECK(contains(e, "area"));
    auto same = tube();
    same[2].b = same[2].a + Eigen::Vector3d(1e-13, 0, 0);  // welded onto corner a
    const std::string e2 = refusal(same);
    CHECK(contains(e2, "liner.stl: triangle 3: degenerate: corners 1 and 2 are one point"));
    auto short_edge = tube();
    short_edge[2].b = short_edge[2].a + Eigen::Vector3d(1e-7, 0, 0);  // not welded, but shorter than 1e-6 of the size
    CHECK(contains(refusal(short_edge), "liner.stl: triangle 3: degenerate: its edge"));
  }

  TEST_CASE("an edge of three triangles is refused as non-manifold") {
    auto soup = tube();
    soup.push_back(soup[2]);  // triangle 25 doubles triangle 3; their edge along P1 is triangle 2's too
    const std::string e = refusal(soup);
    CHECK(contains(e, "liner.stl: triangle 2: non-manifold"));
    CHECK(contains(e, "shared by 3 triangles (2, 3, 25)"));
  }

  TEST_CASE("an inverted triangle is named, not its neighbours") {
    auto soup = tube();
    std::swap(soup[2].b, soup[2].c);
    const std::string e = refusal(soup);
    CHECK(contains(e, "liner.stl: triangle 3: inconsistently wound: triangle 3 is inverted against its neighbour 2"));
    // The last triangle: its neighbours 1 and 23 come first in the file.
    auto last = tube();
    std::swap(last.back().a, last.back().b);
    CHECK(contains(refusal(last), "triangle 24 is inverted against its neighbour 1"));
  }

  TEST_CASE("a hole is refused: the first triangle with an open edge inside the mesh") {
    auto soup = tube();
    soup.erase(soup.begin() + 3);  // triangle 4: its diagonal partner, triangle 3, and side 2's first are left open
    const std::string e = refusal(soup);
    CHECK(contains(e, "liner.stl: triangle 3: not closed: the edge"));
    CHECK(contains(e, "allowed: every edge shared by exactly two triangles"));
  }

  TEST_CASE("an open end that is not planar is refused") {
    auto soup = tube();
    const double x1 = kHalfLength + kOverhang;
    for (auto& t : soup)
      for (Eigen::Vector3d* p : {&t.a, &t.b, &t.c})
        if (p->x() == x1 && p->y() == kRadius) p->x() += 0.001;  // profile corner 0 sticks out at the +x end
    // Now x_max is that one corner; the first triangle's edge at the +x end (corners 1 to 2) is not in its plane.
    CHECK(contains(refusal(soup), "liner.stl: triangle 1: not closed"));
  }

  TEST_CASE("a mesh short of an end wall is refused with both numbers") {
    LinerMeshLimits l = limits();
    l.half_length_m = kHalfLength + 2 * kOverhang;
    const std::string e = refusal(tube(), l);
    CHECK(contains(e, "liner.stl: the mesh spans x = -0.26 m to 0.26 m and does not reach the end walls at x = -0.27 m and 0.27 m"));
    auto shifted = tube();
    for (auto& t : shifted)
      for (Eigen::Vector3d* p : {&t.a, &t.b, &t.c}) p->x() -= 2 * kOverhang;  // reaches -x, not +x
    CHECK(contains(refusal(shifted), "does not reach the end walls"));
    l.half_length_m = std::nan("");
    CHECK(contains(refusal(tube(), l), "does not reach the end walls"));
  }

  TEST_CASE("a corner outside the shell radius is refused with the radius found and allowed") {
    Profile p = polygon(kSides, kRadius);
    p[2] *= 1.1;  // first used by triangle 3, side 1's (x0,P1)(x1,P1)(x1,P2)
    LinerMeshLimits l = limits();
    l.max_radius_m = 0.525;
    const std::string e = refusal(extrude(p, -0.26, 0.26), l);
    CHECK(contains(e, "liner.stl: triangle 3: its corner"));
    CHECK(contains(e, "is 0.55 m from the axis, outside the shell; allowed: at most 0.525 m"));
    l.max_radius_m = 0.551;
    CHECK(refusal(extrude(p, -0.26, 0.26), l) == "");
  }

  TEST_CASE("more triangles than the limit are refused") {
    LinerMeshLimits l = limits();
    l.max_triangles = 2 * kSides - 1;
    CHECK(refusal(tube(), l) == "liner.stl: holds 24 triangles; allowed: at most 23");
    l.max_triangles = 2 * kSides;
    CHECK(refusal(tube(), l) == "");
    CHECK(contains(refusal({}), "liner.stl: holds no triangle"));
  }

  TEST_CASE("a mesh wound outwards is refused as a whole") {
    auto soup = tube();
    for (auto& t : soup) std::swap(t.b, t.c);
    const std::string e = refusal(soup);
    CHECK(contains(e, "liner.stl: wound outwards: the normals point away from the axis"));
    CHECK(contains(e, "reverse the vertex order of every triangle"));
    CHECK(!contains(e, "triangle 1"));
  }

  TEST_CASE("a non-finite corner is refused by its triangle") {
    auto soup = tube();
    soup[6].c.z() = std::numeric_limits<double>::quiet_NaN();
    CHECK(contains(refusal(soup), "liner.stl: triangle 7: a corner is not finite"));
  }

  TEST_CASE("a lifter bar: its two sides and its top are three facets, the side it stands on two, the top the smallest radius") {
    const double bar = 0.06;  // m
    const Profile p = with_bar(polygon(kSides, kRadius), 3, bar);
    const LinerMesh m = make_liner_mesh(extrude(p, -0.26, 0.26), limits(), "bar");
    // Sides 0..2 and 4..11: 11 facets; side 3 cut into P3-A and B-P4 (in one plane, but not edge-connected) and
    // the bar's rising side, top and falling side.
    CHECK(m.facets == kSides + 4);
    CHECK(m.triangles.size() == 2 * p.size());
    check_topology(m);
    const double apothem = kRadius * std::cos(std::numbers::pi / kSides);
    CHECK(std::abs(m.min_radius_m - (apothem - bar)) <= 1e-12 * apothem);  // the top's middle, over side 3's middle
    CHECK(m.max_radius_m == doctest::Approx(kRadius).epsilon(1e-14));
    // The bar's rising side (profile side 4: A -> A', triangles 9 and 10): its normal lies in the cross-section and
    // faces back along side 3, towards P3.
    const Eigen::Vector2d along = (p[4] - p[3]).normalized();
    for (const std::size_t t : {8, 9}) {
      CHECK(std::abs(m.normals[t].x()) < 1e-12);
      CHECK(m.normals[t].y() * along.x() + m.normals[t].z() * along.y() == doctest::Approx(-1).epsilon(1e-12));
    }
    CHECK(m.facet_of[8] == m.facet_of[9]);
    CHECK(m.facet_of[6] != m.facet_of[14]);  // P3-A and B-P4: one plane, two facets
    // Corner A at the -x end touches the facet P3-A and the rising side.
    int found = 0;
    for (std::size_t v = 0; v < m.vertices.size(); ++v)
      if (m.vertices[v] == Eigen::Vector3d(-0.26, p[4].x(), p[4].y())) {
        ++found;
        CHECK(m.vertex_start[v + 1] - m.vertex_start[v] == 2);
        CHECK(m.vertex_facets[std::size_t(m.vertex_start[v])] == m.facet_of[6]);
        CHECK(m.vertex_facets[std::size_t(m.vertex_start[v]) + 1] == m.facet_of[8]);
      }
    CHECK(found == 1);
  }

  TEST_CASE("a triangular lifter: its smallest radius is at its ridge, a corner") {
    const double ridge = 0.05;  // m
    const Profile p = with_ridge(polygon(kSides, kRadius), 7, ridge);
    const LinerMesh m = make_liner_mesh(extrude(p, -0.26, 0.26), limits(), "ridge");
    CHECK(m.facets == kSides + 3);  // 11 whole sides, side 7's two parts, the ridge's two faces
    check_topology(m);
    const double apothem = kRadius * std::cos(std::numbers::pi / kSides);
    CHECK(std::abs(m.min_radius_m - (apothem - ridge)) <= 1e-12 * apothem);
  }

  TEST_CASE("a part around the axis has the smallest radius 0") {
    // A tetrahedron the axis passes through, inside the tube, no corner or edge on the axis: seen along x, the origin
    // lies inside its face at x = -0.1 and inside one of the other three.
    auto soup = tube();
    const Eigen::Vector3d A(-0.1, 0.1, 0), B(-0.1, -0.05, 0.0866), C(-0.1, -0.05, -0.0866), D(0.1, 0.02, 0.01);
    for (const Triangle& t : {Triangle{A, C, B}, Triangle{A, B, D}, Triangle{B, C, D}, Triangle{C, A, D}}) soup.push_back(t);
    const LinerMesh m = make_liner_mesh(soup, limits(), "tetra");
    CHECK(m.facets == kSides + 4);
    CHECK(m.min_radius_m == 0);
    check_topology(m);
  }

  TEST_CASE("neighbours whose normals differ by less than 1e-4 rad are one facet, by more two") {
    // Bend side 2 about its diagonal by moving its corner (x1, P3) inwards; side 3 shares the corner and bends too.
    auto bent = [](double by_m) {
      Profile p = polygon(kSides, kRadius);
      auto soup = extrude(p, -0.26, 0.26);
      const Eigen::Vector3d corner(0.26, p[3].x(), p[3].y()), moved = corner - by_m * Eigen::Vector3d(0, p[3].x(), p[3].y()).normalized();
      for (auto& t : soup)
        for (Eigen::Vector3d* q : {&t.a, &t.b, &t.c})
          if (*q == corner) *q = moved;
      return make_liner_mesh(soup, limits(), "bent");
    };
    // The side is 0.52 m by 0.26 m: a corner moved by d tilts each half by about d / 0.23 m.
    CHECK(bent(1e-6).facets == kSides);
    const LinerMesh m = bent(1e-3);
    CHECK(m.facets == kSides + 2);
    CHECK(m.facet_of[4] != m.facet_of[5]);
    CHECK(m.facet_of[6] != m.facet_of[7]);
    check_topology(m);
  }
}
