#include "engine/grid_broadphase.h"

#include <algorithm>
#include <cmath>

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

void GridBroadphase::bin_small() {
  const size_t n = small_.size();
  cell_start_.clear();
  if (n == 0) return;
  btVector3 lo = small_[0]->m_aabbMin, hi = lo;
  for (const Proxy* p : small_) lo.setMin(p->m_aabbMin), hi.setMax(p->m_aabbMin);
  // Any edge >= the largest box keeps overlapping boxes in neighbouring cells; a coarser one only tests more
  // candidates: the edge is doubled while the grid would be too large.
  double h = cell_m_;  // m
  double cells = 0;
  for (;; h *= 2) {
    nx_ = int((hi.x() - lo.x()) / h) + 1, ny_ = int((hi.y() - lo.y()) / h) + 1, nz_ = int((hi.z() - lo.z()) / h) + 1;
    cells = double(nx_) * ny_ * nz_;
    if (cells <= kMaxCellsPerBox * double(n) + 4096) break;
  }
  const size_t nc = size_t(cells);
  cell_of_.resize(n);
  cell_start_.assign(nc + 1, 0);
  for (size_t i = 0; i < n; ++i) {
    const btVector3 d = (small_[i]->m_aabbMin - lo) / btScalar(h);
    const int ix = std::min(nx_ - 1, int(d.x())), iy = std::min(ny_ - 1, int(d.y())), iz = std::min(nz_ - 1, int(d.z()));
    cell_of_[i] = std::uint32_t((size_t(ix) * size_t(ny_) + size_t(iy)) * size_t(nz_) + size_t(iz));
    ++cell_start_[cell_of_[i] + 1];
  }
  for (size_t k = 0; k < nc; ++k) cell_start_[k + 1] += cell_start_[k];
  sorted_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (size_t i = 0; i < n; ++i) sorted_[fill_[cell_of_[i]]++] = small_[i];  // stable: id order within a cell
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

  // 2. The boxes that go in the grid and the larger ones (non-finite boxes overlap nothing).
  small_.clear();
  large_.clear();
  const btScalar h = btScalar(cell_m_);
  for (auto& p : proxies_) {
    if (!p.alive || !finite(p.m_aabbMin) || !finite(p.m_aabbMax)) continue;
    const btVector3 e = p.m_aabbMax - p.m_aabbMin;
    (e.x() <= h && e.y() <= h && e.z() <= h ? small_ : large_).push_back(&p);
  }
  bin_small();

  // 3. New pairs among grid boxes: each cell with itself and its 13 forward neighbours.
  const size_t nc = cell_count();
  for (size_t k = 0; k < nc; ++k) {
    const std::uint32_t b0 = cell_start_[k], b1 = cell_start_[k + 1];
    if (b0 == b1) continue;
    for (std::uint32_t i = b0; i < b1; ++i)
      for (std::uint32_t j = i + 1; j < b1; ++j) add_if_new(sorted_[i], sorted_[j]);
    const int iz = int(k % size_t(nz_)), iy = int((k / size_t(nz_)) % size_t(ny_)), ix = int(k / (size_t(nz_) * size_t(ny_)));
    for (const Offset& o : kForward) {
      const int jx = ix + o.dx, jy = iy + o.dy, jz = iz + o.dz;
      if (jx >= nx_ || jy < 0 || jy >= ny_ || jz < 0 || jz >= nz_) continue;
      const size_t k2 = (size_t(jx) * size_t(ny_) + size_t(jy)) * size_t(nz_) + size_t(jz);
      const std::uint32_t c0 = cell_start_[k2], c1 = cell_start_[k2 + 1];
      for (std::uint32_t i = b0; i < b1; ++i)
        for (std::uint32_t j = c0; j < c1; ++j) add_if_new(sorted_[i], sorted_[j]);
    }
  }

  // 4. New pairs of the larger boxes (the drum's bodies): against every grid box and each other.
  for (size_t a = 0; a < large_.size(); ++a) {
    for (Proxy* s : small_) add_if_new(large_[a], s);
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
