#include "engine/liner_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>

#include "util/error.h"

namespace millsim {
namespace {

// Tolerances as fractions of the mesh's size (its bounding-box diagonal), so that a mesh in mm scaled to m and one
// drawn in m are judged alike.
constexpr double kWeldFraction = 1e-9;       // vertices this close are one (STL repeats each vertex per triangle)
constexpr double kEdgeFraction = 1e-6;       // a shorter edge makes a triangle degenerate
constexpr double kAreaFraction = 1e-12;      // of the size squared: a smaller area makes a triangle degenerate
constexpr double kPlaneFraction = 1e-9;      // open edges in the end planes, ends at the end walls, radius limit
constexpr double kFacetAngle_rad = 1e-4;     // neighbours whose normals agree this well are one facet (a float STL's noise: ~1e-6)

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::string point(const Eigen::Vector3d& p) {
  char b[128];
  std::snprintf(b, sizeof b, "(%.9g, %.9g, %.9g) m", p.x(), p.y(), p.z());
  return b;
}

double axis_distance(const Eigen::Vector3d& p) { return std::hypot(p.y(), p.z()); }

/// The distance from the origin to the segment p q (2D).
double origin_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
  const Eigen::Vector2d d = q - p;
  const double dd = d.squaredNorm();
  const double s = dd > 0 ? std::clamp(-p.dot(d) / dd, 0.0, 1.0) : 0.0;
  return (p + s * d).norm();
}

/// The smallest distance of a point of the triangle from the x axis: the distance from the origin to the
/// triangle projected onto the y-z plane (0 when the origin lies inside the projection).
double triangle_axis_distance(const Eigen::Vector3d& a3, const Eigen::Vector3d& b3, const Eigen::Vector3d& c3) {
  const Eigen::Vector2d a(a3.y(), a3.z()), b(b3.y(), b3.z()), c(c3.y(), c3.z());
  auto side = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q) { return p.x() * q.y() - p.y() * q.x(); };  // (q - p) x (0 - p)
  const double d1 = side(a, b), d2 = side(b, c), d3 = side(c, a);
  // All three zero: a projection of no area through the origin's line; the segments say whether it reaches the origin.
  const bool flat = d1 == 0 && d2 == 0 && d3 == 0;
  if (!flat && ((d1 >= 0 && d2 >= 0 && d3 >= 0) || (d1 <= 0 && d2 <= 0 && d3 <= 0))) return 0;
  return std::min({origin_to_segment(a, b), origin_to_segment(b, c), origin_to_segment(c, a)});
}

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};

struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    std::uint64_t h = std::uint64_t(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= std::uint64_t(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= std::uint64_t(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return std::size_t(h);
  }
};

/// Welds the soup's corners: a corner within `tol` of a vertex already made takes that vertex, else it makes one.
/// The grid's cells are 8 tol wide, so a ball of radius tol reaches into a neighbouring cell only near a cell
/// face; those few neighbours are searched too, and no pair within tol is missed.
void weld(const std::vector<Triangle>& soup, const Eigen::Vector3d& lo, double tol, std::vector<Eigen::Vector3d>& vertices,
          std::vector<std::array<std::int32_t, 3>>& triangles) {
  const double cell = 8 * tol;
  std::unordered_map<CellKey, std::int32_t, CellHash> head;  // cell -> its latest vertex; next[] chains the rest
  head.reserve(soup.size());
  std::vector<std::int32_t> next;
  vertices.reserve(soup.size() / 2 + 3);
  next.reserve(soup.size() / 2 + 3);
  triangles.resize(soup.size());
  const double tol2 = tol * tol;
  for (std::size_t t = 0; t < soup.size(); ++t) {
    const Eigen::Vector3d* corner[3] = {&soup[t].a, &soup[t].b, &soup[t].c};
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = *corner[k];
      const Eigen::Vector3d g = (p - lo) / cell;
      const CellKey own{std::int64_t(std::floor(g.x())), std::int64_t(std::floor(g.y())), std::int64_t(std::floor(g.z()))};
      // Per axis the cells to search: the own one, and the neighbour whose face is within tol.
      int from[3], to[3];
      for (int i = 0; i < 3; ++i) {
        const double f = g[i] - std::floor(g[i]);
        from[i] = f < 0.125 ? -1 : 0;
        to[i] = f > 0.875 ? 1 : 0;
      }
      std::int32_t found = -1;
      for (int dx = from[0]; dx <= to[0] && found < 0; ++dx)
        for (int dy = from[1]; dy <= to[1] && found < 0; ++dy)
          for (int dz = from[2]; dz <= to[2] && found < 0; ++dz) {
            const auto it = head.find(CellKey{own.x + dx, own.y + dy, own.z + dz});
            for (std::int32_t v = it == head.end() ? -1 : it->second; v >= 0; v = next[std::size_t(v)])
              if ((vertices[std::size_t(v)] - p).squaredNorm() <= tol2) {
                found = v;
                break;
              }
          }
      if (found < 0) {
        found = std::int32_t(vertices.size());
        vertices.push_back(p);
        auto [it, fresh] = head.try_emplace(own, found);
        next.push_back(fresh ? -1 : it->second);
        it->second = found;
      }
      triangles[t][std::size_t(k)] = found;
    }
  }
}

/// One edge of one triangle, by its vertices in ascending order.
struct Edge {
  std::int32_t lo, hi;  // vertex indices, lo < hi
  std::int32_t tri;
  std::int8_t k;        // edge k of tri: corner k -> corner (k + 1) % 3
  bool forward;         // the triangle runs it lo -> hi
};

}  // namespace

std::vector<Triangle> LinerMesh::soup() const {
  std::vector<Triangle> out;
  out.reserve(triangles.size());
  for (const auto& t : triangles) out.push_back(Triangle{vertices[std::size_t(t[0])], vertices[std::size_t(t[1])], vertices[std::size_t(t[2])]});
  return out;
}

LinerMeshLimits liner_mesh_limits(const Scene& scene) {
  LinerMeshLimits lim;
  lim.half_length_m = 0.5 * scene.run.slice_length_m;
  lim.max_radius_m = kLinerRadiusAllowance * scene.mill.radius_m;
  return lim;
}

LinerMesh make_liner_mesh(const std::vector<Triangle>& soup, const LinerMeshLimits& limits, const std::string& source) {
  auto at = [&](std::size_t t) { return source + ": triangle " + std::to_string(t + 1) + ": "; };
  // Indices are int32: a third of its range is the hard limit, whatever max_triangles says.
  const std::size_t max_triangles = std::min<std::size_t>(limits.max_triangles, std::numeric_limits<std::int32_t>::max() / 3);
  if (soup.empty())
    throw InputError(source + ": holds no triangle; allowed: a closed liner mesh of 1 to " + std::to_string(max_triangles) + " triangles");
  // Checked first, before any work: the limit is there for memory and time.
  if (soup.size() > max_triangles)
    throw InputError(source + ": holds " + std::to_string(soup.size()) + " triangles; allowed: at most " + std::to_string(max_triangles));

  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t t = 0; t < soup.size(); ++t)
    for (const Eigen::Vector3d* p : {&soup[t].a, &soup[t].b, &soup[t].c}) {
      if (!p->allFinite()) throw InputError(at(t) + "a corner is not finite " + point(*p) + "; allowed: finite coordinates");
      lo = lo.cwiseMin(*p);
      hi = hi.cwiseMax(*p);
    }
  const double size = (hi - lo).norm();  // m
  if (!(size > 0))
    throw InputError(at(0) + "degenerate: every corner of the mesh is the one point " + point(lo) + "; allowed: triangles of non-zero area");

  LinerMesh m;
  const double weld_tol = kWeldFraction * size;  // m
  weld(soup, lo, weld_tol, m.vertices, m.triangles);
  const std::size_t T = m.triangles.size(), V = m.vertices.size();
  auto vert = [&](std::size_t t, int k) -> const Eigen::Vector3d& { return m.vertices[std::size_t(m.triangles[t][std::size_t(k)])]; };

  // Degenerate triangles.
  const double min_edge = kEdgeFraction * size, min_area = kAreaFraction * size * size;  // m, m^2
  const std::string degenerate_allowed = "; allowed: edges of at least " + num(min_edge) + " m and areas of at least " + num(min_area) +
                                         " m^2 (1e-6 of the mesh's size " + num(size) + " m and 1e-12 of its square)";
  m.normals.resize(T);
  for (std::size_t t = 0; t < T; ++t) {
    const auto& tri = m.triangles[t];
    for (int k = 0; k < 3; ++k)
      if (tri[std::size_t(k)] == tri[std::size_t((k + 1) % 3)])
        throw InputError(at(t) + "degenerate: corners " + std::to_string(k + 1) + " and " + std::to_string((k + 1) % 3 + 1) + " are one point " +
                         point(vert(t, k)) + " (closer than " + num(weld_tol) + " m, welded)" + degenerate_allowed);
    for (int k = 0; k < 3; ++k) {
      const double len = (vert(t, (k + 1) % 3) - vert(t, k)).norm();
      if (len < min_edge)
        throw InputError(at(t) + "degenerate: its edge from " + point(vert(t, k)) + " to " + point(vert(t, (k + 1) % 3)) + " is " + num(len) +
                         " m long" + degenerate_allowed);
    }
    const Eigen::Vector3d c = (vert(t, 1) - vert(t, 0)).cross(vert(t, 2) - vert(t, 0));
    const double area = 0.5 * c.norm();  // m^2
    if (!(area >= min_area)) throw InputError(at(t) + "degenerate: its area is " + num(area) + " m^2" + degenerate_allowed);
    m.normals[t] = c / (2 * area);
  }

  // Edges, grouped by their two vertices; within a group by triangle number.
  std::vector<Edge> edges;
  edges.reserve(3 * T);
  for (std::size_t t = 0; t < T; ++t)
    for (int k = 0; k < 3; ++k) {
      const std::int32_t u = m.triangles[t][std::size_t(k)], v = m.triangles[t][std::size_t((k + 1) % 3)];
      edges.push_back(Edge{std::min(u, v), std::max(u, v), std::int32_t(t), std::int8_t(k), u < v});
    }
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) {
    if (a.lo != b.lo) return a.lo < b.lo;
    if (a.hi != b.hi) return a.hi < b.hi;
    if (a.tri != b.tri) return a.tri < b.tri;
    return a.k < b.k;
  });
  auto edge_text = [&](const Edge& e) { return "from " + point(m.vertices[std::size_t(e.lo)]) + " to " + point(m.vertices[std::size_t(e.hi)]); };

  // Non-manifold edges: the lowest triangle that has one.
  m.neighbour.assign(T, {-1, -1, -1});
  std::vector<std::array<bool, 3>> same_way(T, {false, false, false});  // the edge's other triangle runs it the same way
  std::vector<const Edge*> open;
  {
    std::size_t worst = edges.size(), worst_end = 0;
    for (std::size_t b = 0, e = 0; b < edges.size(); b = e) {
      for (e = b + 1; e < edges.size() && edges[e].lo == edges[b].lo && edges[e].hi == edges[b].hi;) ++e;
      if (e - b > 2) {
        if (worst == edges.size() || edges[b].tri < edges[worst].tri) worst = b, worst_end = e;
      } else if (e - b == 2) {
        const Edge &p = edges[b], &q = edges[b + 1];
        m.neighbour[std::size_t(p.tri)][std::size_t(p.k)] = q.tri;
        m.neighbour[std::size_t(q.tri)][std::size_t(q.k)] = p.tri;
        if (p.forward == q.forward) same_way[std::size_t(p.tri)][std::size_t(p.k)] = same_way[std::size_t(q.tri)][std::size_t(q.k)] = true;
      } else {
        open.push_back(&edges[b]);
      }
    }
    if (worst < edges.size()) {
      std::string list;
      for (std::size_t i = worst; i < worst_end; ++i) list += (i > worst ? ", " : "") + std::to_string(edges[i].tri + 1);
      throw InputError(at(std::size_t(edges[worst].tri)) + "non-manifold: its edge " + edge_text(edges[worst]) + " is shared by " +
                       std::to_string(worst_end - worst) + " triangles (" + list +
                       "); allowed: an edge shared by two triangles, or by one at the mesh's axial ends");
    }
  }

  // Winding: orient each edge-connected part from its first triangle; the triangles that come out reversed and are
  // the fewer (on a tie, those not with the first) are the inverted ones. The lowest of them on the border between the
  // two is named, with its neighbour there. A part that cannot be oriented at all (a Moebius band) names its first
  // conflict.
  {
    std::vector<std::int8_t> parity(T, -1);
    std::size_t best_t = T, best_u = T;
    auto offer = [&](std::size_t t, std::size_t u) {
      if (t < best_t) best_t = t, best_u = u;
    };
    std::vector<std::int32_t> part, stack;
    for (std::size_t seed = 0; seed < T; ++seed) {
      if (parity[seed] >= 0) continue;
      part.clear();
      stack.assign(1, std::int32_t(seed));
      parity[seed] = 0;
      std::size_t reversed = 0;
      std::size_t clash_t = T, clash_u = T;
      while (!stack.empty()) {
        const std::size_t t = std::size_t(stack.back());
        stack.pop_back();
        part.push_back(std::int32_t(t));
        reversed += std::size_t(parity[t]);
        for (std::size_t k = 0; k < 3; ++k) {
          const std::int32_t u = m.neighbour[t][k];
          if (u < 0) continue;
          const std::int8_t want = std::int8_t(parity[t] ^ std::int8_t(same_way[t][k]));
          if (parity[std::size_t(u)] < 0) {
            parity[std::size_t(u)] = want;
            stack.push_back(u);
          } else if (parity[std::size_t(u)] != want && std::min(t, std::size_t(u)) < clash_t) {
            clash_t = std::min(t, std::size_t(u)), clash_u = std::max(t, std::size_t(u));
          }
        }
      }
      if (clash_t < T) {
        offer(clash_t, clash_u);
        continue;
      }
      if (reversed == 0) continue;
      const std::int8_t minority = reversed <= part.size() - reversed ? 1 : 0;
      for (const std::int32_t t : part) {
        if (parity[std::size_t(t)] != minority) continue;
        std::size_t u_best = T;
        for (std::size_t k = 0; k < 3; ++k)
          if (same_way[std::size_t(t)][k]) u_best = std::min(u_best, std::size_t(m.neighbour[std::size_t(t)][k]));
        if (u_best < T) offer(std::size_t(t), u_best);
      }
    }
    if (best_t < T) {
      std::string shared;
      for (std::size_t k = 0; k < 3; ++k)
        if (std::size_t(m.neighbour[best_t][k]) == best_u && same_way[best_t][k])
          shared = " (both run their shared edge from " + point(vert(best_t, int(k))) + " to " + point(vert(best_t, int(k + 1) % 3)) + ")";
      throw InputError(at(best_t) + "inconsistently wound: triangle " + std::to_string(best_t + 1) + " is inverted against its neighbour " +
                       std::to_string(best_u + 1) + shared +
                       "; allowed: the two triangles of an edge traversing it in opposite directions "
                       "(every triangle a -> b -> c the same way round)");
    }
  }

  // Open edges: only in the planes of the mesh's two axial ends, where the end walls close the slice.
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  for (const auto& p : m.vertices) x_min = std::min(x_min, p.x()), x_max = std::max(x_max, p.x());
  const double plane_tol = kPlaneFraction * size;  // m
  {
    auto at_end = [&](const Edge& e) {
      const double xa = m.vertices[std::size_t(e.lo)].x(), xb = m.vertices[std::size_t(e.hi)].x();
      return (xa - x_min <= plane_tol && xb - x_min <= plane_tol) || (x_max - xa <= plane_tol && x_max - xb <= plane_tol);
    };
    const Edge* worst = nullptr;
    for (const Edge* e : open)
      if (!at_end(*e) && (!worst || e->tri < worst->tri)) worst = e;
    if (worst)
      throw InputError(at(std::size_t(worst->tri)) + "not closed: the edge " + edge_text(*worst) + " of triangle " + std::to_string(worst->tri + 1) +
                       " is open and not at the mesh's axial ends (x = " + num(x_min) + " m and x = " + num(x_max) +
                       " m); allowed: every edge shared by exactly two triangles, except the edges in the planes of the two ends");
  }

  // The ends at the end walls (NaN limits fail too).
  const double h = limits.half_length_m;  // m
  if (!(x_min <= -h + plane_tol) || !(x_max >= h - plane_tol))
    throw InputError(source + ": the mesh spans x = " + num(x_min) + " m to " + num(x_max) + " m and does not reach the end walls at x = " + num(-h) +
                     " m and " + num(h) + " m; allowed: x_min <= " + num(-h) + " m and x_max >= " + num(h) +
                     " m (a mesh as long as the slice, or longer)");

  // Inside the shell: the lowest triangle with a corner beyond the radius.
  std::vector<double> radius(V);  // m
  for (std::size_t v = 0; v < V; ++v) radius[v] = axis_distance(m.vertices[v]);
  for (std::size_t t = 0; t < T; ++t)
    for (int k = 0; k < 3; ++k) {
      const double r = radius[std::size_t(m.triangles[t][std::size_t(k)])];
      if (!(r <= limits.max_radius_m + plane_tol))
        throw InputError(at(t) + "its corner " + point(vert(t, k)) + " is " + num(r) + " m from the axis, outside the shell; allowed: at most " +
                         num(limits.max_radius_m) + " m from the axis");
    }

  // Wound into the drum: the area-weighted normals point towards the axis. A centroid on the axis has no outward
  // direction and counts nothing.
  {
    double sum = 0;  // m^2
    for (std::size_t t = 0; t < T; ++t) {
      const Eigen::Vector3d c = (vert(t, 0) + vert(t, 1) + vert(t, 2)) / 3;
      const double r = std::hypot(c.y(), c.z());
      if (r == 0) continue;
      const double area = 0.5 * (vert(t, 1) - vert(t, 0)).cross(vert(t, 2) - vert(t, 0)).norm();
      sum += area * (m.normals[t].y() * c.y() + m.normals[t].z() * c.z()) / r;
    }
    if (!(sum < 0))
      throw InputError(source + ": wound outwards: the normals point away from the axis (their area-weighted outward part is " + num(sum) +
                       " m^2); reverse the vertex order of every triangle; allowed: triangles wound (a -> b -> c, right-hand rule) so that their "
                       "normals point into the drum");
  }

  // Facets: flood fill over neighbours whose normals agree within kFacetAngle_rad (the sine of the angle, from the
  // cross product, is exact where 1 - cos would be lost in rounding).
  const double sin_limit = std::sin(kFacetAngle_rad);
  m.facet_of.assign(T, -1);
  {
    std::vector<std::int32_t> stack;
    for (std::size_t seed = 0; seed < T; ++seed) {
      if (m.facet_of[seed] >= 0) continue;
      const std::int32_t f = m.facets++;
      m.facet_of[seed] = f;
      stack.assign(1, std::int32_t(seed));
      while (!stack.empty()) {
        const std::size_t t = std::size_t(stack.back());
        stack.pop_back();
        for (std::size_t k = 0; k < 3; ++k) {
          const std::int32_t u = m.neighbour[t][k];
          if (u < 0 || m.facet_of[std::size_t(u)] >= 0) continue;
          const Eigen::Vector3d &a = m.normals[t], &b = m.normals[std::size_t(u)];
          if (a.dot(b) > 0 && a.cross(b).norm() < sin_limit) {
            m.facet_of[std::size_t(u)] = f;
            stack.push_back(u);
          }
        }
      }
    }
  }
  m.facet_start.assign(std::size_t(m.facets) + 1, 0);
  for (const std::int32_t f : m.facet_of) ++m.facet_start[std::size_t(f) + 1];
  for (std::size_t f = 0; f < std::size_t(m.facets); ++f) m.facet_start[f + 1] += m.facet_start[f];
  m.facet_triangles.resize(T);
  {
    std::vector<std::int32_t> fill(m.facet_start.begin(), m.facet_start.end() - 1);
    for (std::size_t t = 0; t < T; ++t) m.facet_triangles[std::size_t(fill[std::size_t(m.facet_of[t])]++)] = std::int32_t(t);  // ascending t
  }

  // The facets at each vertex: (vertex, facet) pairs sorted and made unique.
  {
    std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
    pairs.reserve(3 * T);
    for (std::size_t t = 0; t < T; ++t)
      for (const std::int32_t v : m.triangles[t]) pairs.emplace_back(v, m.facet_of[t]);
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    m.vertex_start.assign(V + 1, 0);
    m.vertex_facets.resize(pairs.size());
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      ++m.vertex_start[std::size_t(pairs[i].first) + 1];
      m.vertex_facets[i] = pairs[i].second;
    }
    for (std::size_t v = 0; v < V; ++v) m.vertex_start[v + 1] += m.vertex_start[v];
  }

  m.min_radius_m = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < T; ++t) m.min_radius_m = std::min(m.min_radius_m, triangle_axis_distance(vert(t, 0), vert(t, 1), vert(t, 2)));
  m.max_radius_m = *std::max_element(radius.begin(), radius.end());
  m.x_min_m = x_min;
  m.x_max_m = x_max;
  return m;
}

}  // namespace millsim
