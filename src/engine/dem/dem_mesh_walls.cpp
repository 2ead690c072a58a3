#include "engine/dem/dem_mesh_walls.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace millsim {
namespace {

/// Closest point of triangle abc to p and its region (Ericson, Real-Time Collision Detection, 5.1.5): 0 the face,
/// 1 + k edge k (corner k to corner k + 1), 4 + k corner k.
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                    int& region) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return region = 4, a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return region = 5, b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return region = 1, a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return region = 6, c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return region = 3, a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return region = 2, b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1 / (va + vb + vc);
  region = 0;
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Two closest points count as the same when they lie closer than this. m
constexpr double kSamePoint = 1e-9;

}  // namespace

DemMeshWalls::DemMeshWalls(std::shared_ptr<const LinerMesh> mesh, double reach) : mesh_(std::move(mesh)) {
  const LinerMesh& m = *mesh_;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& v : m.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  lo.array() -= reach;
  hi.array() += reach;
  // Cells of the reach, or larger when that would make more than ~4 million cells.
  cell_ = std::max(reach, 1e-6);
  const Eigen::Vector3d ext = hi - lo;
  while ((ext / cell_).array().ceil().prod() > 4e6) cell_ *= 1.25;
  lo_ = lo;
  nx_ = std::max(1, int(std::ceil(ext.x() / cell_)));
  ny_ = std::max(1, int(std::ceil(ext.y() / cell_)));
  nz_ = std::max(1, int(std::ceil(ext.z() / cell_)));
  // Each triangle's box, grown by the reach, names the cells its facet may be reached from.
  std::vector<std::pair<std::int32_t, std::int32_t>> entries;  // (cell, facet)
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    Eigen::Vector3d a = m.vertices[size_t(m.triangles[t][0])], b = a;
    for (int k = 1; k < 3; ++k) a = a.cwiseMin(m.vertices[size_t(m.triangles[t][size_t(k)])]), b = b.cwiseMax(m.vertices[size_t(m.triangles[t][size_t(k)])]);
    const Eigen::Array3i i0 = ((a.array() - reach - lo_.array()) / cell_).floor().cast<int>().max(0);
    const Eigen::Array3i i1 = ((b.array() + reach - lo_.array()) / cell_).floor().cast<int>().min(Eigen::Array3i(nx_ - 1, ny_ - 1, nz_ - 1));
    for (int i = i0.x(); i <= i1.x(); ++i)
      for (int j = i0.y(); j <= i1.y(); ++j)
        for (int k = i0.z(); k <= i1.z(); ++k) entries.emplace_back(std::int32_t((i * ny_ + j) * nz_ + k), m.facet_of[t]);
  }
  std::sort(entries.begin(), entries.end());
  entries.erase(std::unique(entries.begin(), entries.end()), entries.end());
  const size_t cells = size_t(nx_) * size_t(ny_) * size_t(nz_);
  cell_start_.assign(cells + 1, 0);
  cell_facet_.reserve(entries.size());
  for (const auto& [c, f] : entries) ++cell_start_[size_t(c) + 1], cell_facet_.push_back(f);
  for (size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
}

int DemMeshWalls::cell_of(const Eigen::Vector3d& xd) const {
  const Eigen::Array3d u = (xd - lo_).array() / cell_;
  if (!(u.minCoeff() >= 0)) return -1;  // outside the grid (or not finite): no facet within reach
  const int i = int(u.x()), j = int(u.y()), k = int(u.z());
  if (i >= nx_ || j >= ny_ || k >= nz_) return -1;
  return (i * ny_ + j) * nz_ + k;
}

DemMeshWalls::Closest DemMeshWalls::closest_on_facet(int f, const Eigen::Vector3d& xd) const {
  const LinerMesh& m = *mesh_;
  Closest best;
  best.d2 = std::numeric_limits<double>::infinity();
  for (std::int32_t s = m.facet_start[size_t(f)]; s < m.facet_start[size_t(f) + 1]; ++s) {
    const int t = m.facet_triangles[size_t(s)];
    const auto& v = m.triangles[size_t(t)];
    int region = 0;
    const Eigen::Vector3d q = closest_on_triangle(xd, m.vertices[size_t(v[0])], m.vertices[size_t(v[1])], m.vertices[size_t(v[2])], region);
    const double d2 = (xd - q).squaredNorm();
    if (d2 < best.d2) best = {q, d2, t, region};
  }
  return best;
}

bool DemMeshWalls::touch(int f, const Eigen::Vector3d& x, double r, WallHit& hit) const {
  const LinerMesh& m = *mesh_;
  const Eigen::Vector3d xd = to_drum(x);
  const Closest c = closest_on_facet(f, xd);
  if (c.tri < 0) return false;
  const Eigen::Vector3d& n = m.normals[size_t(c.tri)];
  const auto& tri = m.triangles[size_t(c.tri)];
  // Is the closest point on the facet's boundary? An edge is when the triangle across it lies in another facet
  // (or none); a corner is when any facet but this one touches it.
  std::int32_t others[64];  // a corner of more than 64 facets keeps its first 64
  int n_others = 0;
  bool boundary = false;
  if (c.region >= 1 && c.region <= 3) {
    const int across = m.neighbour[size_t(c.tri)][size_t(c.region - 1)];
    if (across < 0 || m.facet_of[size_t(across)] != f) {
      boundary = true;
      if (across >= 0) others[n_others++] = m.facet_of[size_t(across)];
    }
  } else if (c.region >= 4) {
    const int v = tri[size_t(c.region - 4)];
    for (std::int32_t s = m.vertex_start[size_t(v)]; s < m.vertex_start[size_t(v) + 1]; ++s) {
      const int g = m.vertex_facets[size_t(s)];
      if (g == f) continue;
      boundary = true;
      if (n_others < 64) others[n_others++] = g;
    }
  }
  const double signed_d = (xd - c.q).dot(n);
  double overlap = 0;
  Eigen::Vector3d normal;
  if (!boundary) {
    // The face (or a seam inside the facet): one-sided, a centre up to one radius behind it pushed back out.
    if (signed_d >= r || signed_d <= -r) return false;
    overlap = r - signed_d;
    normal = n;
  } else {
    if (c.d2 >= r * r || signed_d <= 0) return false;  // edges and corners act from the front only
    // The mesh's edge or corner: counted when every facet there has the same closest point, by the lowest of them.
    // A lower facet there either counts it (the same closest point) or has a nearer point of its own: not this one.
    for (int k = 0; k < n_others; ++k)
      if (others[k] < f) return false;
    for (int k = 0; k < n_others; ++k)
      if ((closest_on_facet(others[k], xd).q - c.q).squaredNorm() > kSamePoint * kSamePoint) return false;
    const double d = std::sqrt(c.d2);
    overlap = r - d;
    normal = (xd - c.q) / d;
  }
  hit.point = to_mill(c.q);
  hit.normal = to_mill(normal);
  hit.overlap_m = overlap;
  return true;
}

}  // namespace millsim
