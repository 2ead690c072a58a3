#include "engine/bullet/grid_broadphase.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace millsim {

namespace {
/// The 13 neighbour cells after a cell in (x, y, z) lexicographic order: with the cell itself, every pair
/// of neighbouring cells is visited once.
struct Offset {
  int dx, dy, dz;
};
constexpr Offset kForward[13] = {{0, 0, 1},  {0, 1, -1}, {0, 1, 0},  {0, 1, 1},  {1, -1, -1}, {1, -1, 0}, {1, -1, 1},
                                 {1, 0, -1}, {1, 0, 0},  {1, 0, 1},  {1, 1, -1}, {1, 1, 0},   {1, 1, 1}};
/// A grid of more cells than this per box is coarsened (a box far from the rest would otherwise make a
/// grid of the whole empty space between).
constexpr double kMaxCellsPerBox = 8.0;

bool finite(const btVector3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }
}  // namespace

GridBroadphase::GridBroadphase(double cell_m, btOverlappingPairCache* cache) : cell_m_(cell_m), cache_(cache) {}

btBroadphaseProxy* GridBroadphase::createProxy(const btVector3& aabbMin, const btVector3& aabbMax, int /*shapeType*/, void* userPtr,
                                               int collisionFilterGroup, int collisionFilterMask, btDispatcher* /*dispatcher*/) {
  Proxy& p = proxies_.emplace_back();
  p.m_clientObject = userPtr;
  p.m_collisionFilterGroup = collisionFilterGroup;
  p.m_collisionFilterMask = collisionFilterMask;
  p.m_uniqueId = int(proxies_.size());  // 1, 2, 3, ...: as bt32BitAxisSweep3's first handles
  p.m_aabbMin = aabbMin;
  p.m_aabbMax = aabbMax;
  // Its pairs are found at the next update (has_prev false: every overlap is new then).
  return &p;
}

void GridBroadphase::destroyProxy(btBroadphaseProxy* proxy, btDispatcher* dispatcher) {
  cache_->removeOverlappingPairsContainingProxy(proxy, dispatcher);
  static_cast<Proxy*>(proxy)->alive = false;
}

void GridBroadphase::setAabb(btBroadphaseProxy* proxy, const btVector3& aabbMin, const btVector3& aabbMax, btDispatcher* /*dispatcher*/) {
  proxy->m_aabbMin = aabbMin;
  proxy->m_aabbMax = aabbMax;
}

void GridBroadphase::getAabb(btBroadphaseProxy* proxy, btVector3& aabbMin, btVector3& aabbMax) const {
  aabbMin = proxy->m_aabbMin;
  aabbMax = proxy->m_aabbMax;
}

void GridBroadphase::rayTest(const btVector3& /*rayFrom*/, const btVector3& /*rayTo*/, btBroadphaseRayCallback& rayCallback,
                             const btVector3& /*aabbMin*/, const btVector3& /*aabbMax*/) {
  for (auto& p : proxies_)
    if (p.alive) rayCallback.process(&p);
}

void GridBroadphase::aabbTest(const btVector3& aabbMin, const btVector3& aabbMax, btBroadphaseAabbCallback& callback) {
  for (auto& p : proxies_)
    if (p.alive && overlap(p.m_aabbMin, p.m_aabbMax, aabbMin, aabbMax)) callback.process(&p);
}

void GridBroadphase::getBroadphaseAabb(btVector3& aabbMin, btVector3& aabbMax) const {
  bool any = false;
  for (const auto& p : proxies_) {
    if (!p.alive) continue;
    if (!any) aabbMin = p.m_aabbMin, aabbMax = p.m_aabbMax, any = true;
    aabbMin.setMin(p.m_aabbMin);
    aabbMax.setMax(p.m_aabbMax);
  }
  if (!any) aabbMin = aabbMax = btVector3(0, 0, 0);
}

void GridBroadphase::add_if_new(Proxy* a, Proxy* b) {
  if (!overlap(a->m_aabbMin, a->m_aabbMax, b->m_aabbMin, b->m_aabbMax)) return;
  // Overlapping at the last update as well: the pair is in the cache already (or the filter refused it).
  if (a->has_prev && b->has_prev && overlap(a->prev_min, a->prev_max, b->prev_min, b->prev_max)) return;
  cache_->addOverlappingPair(a, b);  // the cache applies the collision filter and orders the two by id
}

GridBroadphase::Box GridBroadphase::box_of(const Proxy& p) {
  if (p.has_prev) return {p.m_aabbMin, p.m_aabbMax, p.prev_min, p.prev_max};
  const btScalar inf = std::numeric_limits<btScalar>::infinity();
  return {p.m_aabbMin, p.m_aabbMax, btVector3(inf, inf, inf), btVector3(-inf, -inf, -inf)};
}

void GridBroadphase::Grid::bin(double h0) {
  const size_t n = boxes.size();
  cell_start.clear();
  if (n == 0) return;
  btVector3 hi = boxes[0]->m_aabbMin;
  lo = hi;
  for (const Proxy* p : boxes) lo.setMin(p->m_aabbMin), hi.setMax(p->m_aabbMin);
  // Any edge >= the largest box keeps overlapping boxes in neighbouring cells; a coarser one only tests more
  // candidates: the edge is doubled while the grid would be too large.
  double cells = 0;
  for (h = h0;; h *= 2) {
    nx = int((hi.x() - lo.x()) / h) + 1, ny = int((hi.y() - lo.y()) / h) + 1, nz = int((hi.z() - lo.z()) / h) + 1;
    cells = double(nx) * ny * nz;
    if (cells <= kMaxCellsPerBox * double(n) + 4096) break;
  }
  const size_t nc = size_t(cells);
  cell_of.resize(n);
  cell_start.assign(nc + 1, 0);
  for (size_t i = 0; i < n; ++i) {
    const btVector3 d = (boxes[i]->m_aabbMin - lo) / btScalar(h);
    const int ix = std::min(nx - 1, int(d.x())), iy = std::min(ny - 1, int(d.y())), iz = std::min(nz - 1, int(d.z()));
    cell_of[i] = std::uint32_t((size_t(ix) * size_t(ny) + size_t(iy)) * size_t(nz) + size_t(iz));
    ++cell_start[cell_of[i] + 1];
  }
  for (size_t k = 0; k < nc; ++k) cell_start[k + 1] += cell_start[k];
  sorted.resize(n);
  packed.resize(n);
  rank.resize(n);
  fill.assign(cell_start.begin(), cell_start.end() - 1);
  for (size_t i = 0; i < n; ++i) {  // stable: id order within a cell
    const std::uint32_t at = fill[cell_of[i]]++;
    sorted[at] = boxes[i];
    packed[at] = box_of(*boxes[i]);
    rank[at] = std::uint32_t(i);
  }
}

void GridBroadphase::pairs_within(const Grid& g) {
  const size_t nc = g.cells();
  const Box* box = g.packed.data();
  for (size_t k = 0; k < nc; ++k) {
    const std::uint32_t b0 = g.cell_start[k], b1 = g.cell_start[k + 1];
    if (b0 == b1) continue;
    for (std::uint32_t i = b0; i < b1; ++i)
      for (std::uint32_t j = i + 1; j < b1; ++j)
        if (is_new(box[i], box[j])) cache_->addOverlappingPair(g.sorted[i], g.sorted[j]);
    const int iz = int(k % size_t(g.nz)), iy = int((k / size_t(g.nz)) % size_t(g.ny)), ix = int(k / (size_t(g.nz) * size_t(g.ny)));
    for (const Offset& o : kForward) {
      const int jx = ix + o.dx, jy = iy + o.dy, jz = iz + o.dz;
      if (jx >= g.nx || jy < 0 || jy >= g.ny || jz < 0 || jz >= g.nz) continue;
      const size_t k2 = (size_t(jx) * size_t(g.ny) + size_t(jy)) * size_t(g.nz) + size_t(jz);
      const std::uint32_t c0 = g.cell_start[k2], c1 = g.cell_start[k2 + 1];
      for (std::uint32_t i = b0; i < b1; ++i)
        for (std::uint32_t j = c0; j < c1; ++j)
          if (is_new(box[i], box[j])) cache_->addOverlappingPair(g.sorted[i], g.sorted[j]);
    }
  }
}

namespace {
/// Calls visit(j) for each box j of g (its place in g.sorted) whose lower corner lies in [a.min - reach,
/// a.max] on every axis: every box of g of edge <= reach that can overlap a, cell row by cell row.
template <class Grid, class Visit>
void for_each_reachable(const btBroadphaseProxy& a, const Grid& g, double reach, Visit&& visit) {
  const btVector3 &mn = a.m_aabbMin, &mx = a.m_aabbMax;
  const int x0 = Grid::axis_cell(mn.x() - reach, g.lo.x(), g.h, g.nx), x1 = Grid::axis_cell(mx.x(), g.lo.x(), g.h, g.nx);
  const int y0 = Grid::axis_cell(mn.y() - reach, g.lo.y(), g.h, g.ny), y1 = Grid::axis_cell(mx.y(), g.lo.y(), g.h, g.ny);
  const int z0 = Grid::axis_cell(mn.z() - reach, g.lo.z(), g.h, g.nz), z1 = Grid::axis_cell(mx.z(), g.lo.z(), g.h, g.nz);
  for (int ix = x0; ix <= x1; ++ix)
    for (int iy = y0; iy <= y1; ++iy) {
      const size_t row = (size_t(ix) * size_t(g.ny) + size_t(iy)) * size_t(g.nz);
      const std::uint32_t c0 = g.cell_start[row + size_t(z0)], c1 = g.cell_start[row + size_t(z1) + 1];  // z cells are contiguous
      for (std::uint32_t j = c0; j < c1; ++j) visit(j);
    }
}
}  // namespace

void GridBroadphase::pairs_against(Proxy* a, const Grid& g, double reach) {
  if (g.cells() == 0) return;
  const Box ab = box_of(*a);
  for_each_reachable(*a, g, reach, [&](std::uint32_t j) {
    if (is_new(ab, g.packed[j])) cache_->addOverlappingPair(a, g.sorted[j]);
  });
}

void GridBroadphase::pairs_of_large(Proxy* a, const Grid& g, double reach) {
  if (g.cells() == 0) return;
  const Box ab = box_of(*a);
  found_.clear();
  for_each_reachable(*a, g, reach, [&](std::uint32_t j) {
    if (is_new(ab, g.packed[j])) found_.push_back(g.rank[j]);
  });
  std::sort(found_.begin(), found_.end());
  for (const std::uint32_t r : found_) cache_->addOverlappingPair(a, g.boxes[r]);
}

void GridBroadphase::calculateOverlappingPairs(btDispatcher* dispatcher) {
  // 1. Pairs whose boxes came apart.
  stale_.clear();
  btBroadphasePairArray& pairs = cache_->getOverlappingPairArray();
  for (int i = 0; i < pairs.size(); ++i) {
    const btBroadphasePair& pr = pairs[i];
    if (!overlap(pr.m_pProxy0->m_aabbMin, pr.m_pProxy0->m_aabbMax, pr.m_pProxy1->m_aabbMin, pr.m_pProxy1->m_aabbMax))
      stale_.emplace_back(pr.m_pProxy0, pr.m_pProxy1);
  }
  for (const auto& [a, b] : stale_) cache_->removeOverlappingPair(a, b, dispatcher);

  // 2. The boxes that go in the grids and the larger ones (non-finite boxes overlap nothing).
  coarse_.boxes.clear();
  fine_.boxes.clear();
  large_.clear();
  const btScalar h = btScalar(cell_m_), half = btScalar(0.5 * cell_m_);
  double fine_edge = 0;  // this update's largest fine box edge (0: no fine grid). m
  for (auto& p : proxies_) {
    if (!p.alive || !finite(p.m_aabbMin) || !finite(p.m_aabbMax)) continue;
    const btVector3 e = p.m_aabbMax - p.m_aabbMin;
    const btScalar edge = std::max(e.x(), std::max(e.y(), e.z()));
    if (edge <= half) {
      fine_.boxes.push_back(&p);
      fine_edge = std::max(fine_edge, double(edge));
    } else {
      (edge <= h ? coarse_.boxes : large_).push_back(&p);
    }
  }
  // A fine grid only pays beside larger boxes; alone, its boxes take the coarse grid's place.
  if (coarse_.boxes.empty()) std::swap(coarse_.boxes, fine_.boxes), fine_edge = 0;
  coarse_.bin(cell_m_);
  fine_.bin(fine_edge);  // nothing to bin when empty

  // 3. New pairs within each grid, then of each coarse box with the fine boxes it can reach.
  pairs_within(coarse_);
  pairs_within(fine_);
  for (Proxy* a : coarse_.boxes) pairs_against(a, fine_, fine_edge);

  // 4. New pairs of the larger boxes (the drum's bodies): each against the grid cells its box reaches, the
  // new pairs in the boxes' id order (as a scan of every box adds them: the 24 shell segments and 2 end walls
  // had been tested against every box, 26 x N tests a step, the largest part of this update on the paper
  // slice), then against each other.
  for (size_t a = 0; a < large_.size(); ++a) {
    pairs_of_large(large_[a], coarse_, coarse_.h);
    pairs_of_large(large_[a], fine_, fine_edge);
    for (size_t b = a + 1; b < large_.size(); ++b) add_if_new(large_[a], large_[b]);
  }

  // 5. This update's boxes are the next one's "last".
  for (auto& p : proxies_) {
    p.prev_min = p.m_aabbMin;
    p.prev_max = p.m_aabbMax;
    p.has_prev = p.alive;
  }
}

}  // namespace millsim
