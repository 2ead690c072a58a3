// GridBroadphase: a uniform-grid broadphase behind Bullet's btBroadphaseInterface, O(1) per body at any
// slice length (docs/bullet.md, "Cost against body count").
//
// Bullet's sweep-and-prune keeps the bodies' AABB endpoints sorted on three axes. A mill slice made longer
// along the axis (x) packs ever more endpoints on the y and z axes, so every moving body swaps past a number
// of endpoints proportional to the body count: its cost per body grows with N. This broadphase bins the
// particles' AABBs by their lower corner in cells as large as the largest particle AABB (two overlapping
// boxes then lie in neighbouring cells), and every step
//   1. drops the cached pairs whose AABBs no longer overlap,
//   2. adds the pairs that overlap now and did not at the last step (grid neighbours for particle boxes;
//      each of the few larger boxes, the drum's shell segments and end walls, against the grid cells its
//      box reaches, its new pairs in the boxes' id order, as a scan of every box would add them).
// Two grids: boxes no larger than half the cell (coal beside balls) go in a fine grid of their own size,
// the others in the coarse one. A coarse cell of 10 mm coal held ~16 spheres and every sphere was tested
// against ~220 boxes a step (its cost in the 15 % coal slice: docs/bullet.md, "The uniform-grid
// broadphase"); now coal meets coal in the fine grid and
// a ball scans the fine cells its box can reach. A charge of one size uses the coarse grid alone, with
// the same order of new pairs as before the fine grid.
// The pair cache then holds exactly the pairs whose AABBs overlap, as sweep-and-prune's does (the same
// pairs; only the order in which new ones are appended differs). New pairs are added in cell order, so a
// run is deterministic.
//
// The proxies' unique ids run 1, 2, 3, ... in creation order, like bt32BitAxisSweep3's handles, so the
// engine's sorts by id (SortablePairCache, the manifold sort) see the same ids.
#pragma once

#include <BulletCollision/BroadphaseCollision/btBroadphaseInterface.h>
#include <BulletCollision/BroadphaseCollision/btBroadphaseProxy.h>
#include <BulletCollision/BroadphaseCollision/btOverlappingPairCache.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <vector>
#if defined(__SSE__) && !defined(BT_USE_DOUBLE_PRECISION)
#include <xmmintrin.h>
#endif

namespace millsim {

class GridBroadphase final : public btBroadphaseInterface {
 public:
  /// cell_m: the cell edge, at least the largest AABB edge of the boxes that should go in the grid (larger
  /// boxes scan the cells they reach instead). m. `cache` is the pair cache to fill (not owned).
  GridBroadphase(double cell_m, btOverlappingPairCache* cache);
  ~GridBroadphase() override = default;

  btBroadphaseProxy* createProxy(const btVector3& aabbMin, const btVector3& aabbMax, int shapeType, void* userPtr, int collisionFilterGroup,
                                 int collisionFilterMask, btDispatcher* dispatcher) override;
  void destroyProxy(btBroadphaseProxy* proxy, btDispatcher* dispatcher) override;
  void setAabb(btBroadphaseProxy* proxy, const btVector3& aabbMin, const btVector3& aabbMax, btDispatcher* dispatcher) override;
  void getAabb(btBroadphaseProxy* proxy, btVector3& aabbMin, btVector3& aabbMax) const override;
  /// Every live proxy is offered to the callback (millsim casts no rays; this is correct, not fast).
  void rayTest(const btVector3& rayFrom, const btVector3& rayTo, btBroadphaseRayCallback& rayCallback, const btVector3& aabbMin,
               const btVector3& aabbMax) override;
  void aabbTest(const btVector3& aabbMin, const btVector3& aabbMax, btBroadphaseAabbCallback& callback) override;
  void calculateOverlappingPairs(btDispatcher* dispatcher) override;
  btOverlappingPairCache* getOverlappingPairCache() override { return cache_; }
  const btOverlappingPairCache* getOverlappingPairCache() const override { return cache_; }
  void getBroadphaseAabb(btVector3& aabbMin, btVector3& aabbMax) const override;
  void printStats() override {}

  /// Grid cells in use at the last update, both grids (for tests and diagnostics).
  std::size_t cell_count() const { return coarse_.cells() + fine_.cells(); }
  /// Boxes in the fine grid at the last update.
  std::size_t fine_count() const { return fine_.boxes.size(); }
  /// Boxes larger than a cell on some axis at the last update (tested against the cells they reach).
  std::size_t large_count() const { return large_.size(); }

 private:
  struct Proxy : btBroadphaseProxy {
    btVector3 prev_min, prev_max;  // AABB at the last calculateOverlappingPairs. m
    bool has_prev = false;         // false until the proxy's first update: every overlap then is new
    bool alive = true;
  };
  static bool overlap(const btVector3& amin, const btVector3& amax, const btVector3& bmin, const btVector3& bmax) {
    return amin.x() <= bmax.x() && amax.x() >= bmin.x() && amin.y() <= bmax.y() && amax.y() >= bmin.y() && amin.z() <= bmax.z() &&
           amax.z() >= bmin.z();
  }
  /// A box as the pair tests read it: this update's AABB and the last one's, side by side in cell order (a
  /// test then reads one 64-byte record of consecutive memory, not two proxies scattered in the deque). A
  /// box without a last AABB has an empty one (+inf to -inf), which overlaps nothing.
  struct Box {
    btVector3 min, max;            // m
    btVector3 prev_min, prev_max;  // m
  };
  static Box box_of(const Proxy& p);
  /// The pair overlaps now and did not at the last update (add_if_new's test, on the records).
  /// Without a branch per axis: most tests overlap on some axes and not on others, and each guess the CPU
  /// got wrong cost more than the whole test (SSE: the three axes at once, the fourth lane left out).
  static bool is_new(const Box& a, const Box& b) {
#if defined(__SSE__) && !defined(BT_USE_DOUBLE_PRECISION)
    const auto axes = [](const btVector3& amin, const btVector3& amax, const btVector3& bmin, const btVector3& bmax) {
      const __m128 le = _mm_cmple_ps(_mm_loadu_ps(amin.m_floats), _mm_loadu_ps(bmax.m_floats));
      const __m128 ge = _mm_cmpge_ps(_mm_loadu_ps(amax.m_floats), _mm_loadu_ps(bmin.m_floats));
      return _mm_movemask_ps(_mm_and_ps(le, ge)) & 7;
    };
    return (axes(a.min, a.max, b.min, b.max) == 7) & (axes(a.prev_min, a.prev_max, b.prev_min, b.prev_max) != 7);
#else
    return overlap(a.min, a.max, b.min, b.max) && !overlap(a.prev_min, a.prev_max, b.prev_min, b.prev_max);
#endif
  }
  /// One grid: boxes binned by their lower corner in cubic cells of edge h.
  struct Grid {
    std::vector<Proxy*> boxes;               // this update's boxes (id order)
    std::vector<std::uint32_t> cell_start;   // boxes sorted by cell: cell k holds [cell_start[k], cell_start[k + 1])
    std::vector<std::uint32_t> cell_of;      // scratch: each box's cell
    std::vector<Proxy*> sorted;              // boxes in cell order (id order within a cell)
    std::vector<Box> packed;                 // their AABBs, in the same order
    std::vector<std::uint32_t> rank;         // each sorted box's index in `boxes` (its id order)
    std::vector<std::uint32_t> fill;         // scratch: each cell's next free slot in sorted
    btVector3 lo{0, 0, 0};                   // lowest lower corner. m
    double h = 0;                            // cell edge (doubled from the nominal while the grid would be too large). m
    int nx = 0, ny = 0, nz = 0;              // dimensions, cells
    std::size_t cells() const { return cell_start.empty() ? 0 : cell_start.size() - 1; }
    /// Bins `boxes` with a nominal edge h0 (>= every box's edge).
    void bin(double h0);
    /// Cell index along one axis of a coordinate, clamped to the grid.
    static int axis_cell(double c, double lo, double h, int n) { return std::clamp(int(std::floor((c - lo) / h)), 0, n - 1); }
  };
  /// Adds the pair if the two boxes overlap now and did not at the last update.
  void add_if_new(Proxy* a, Proxy* b);
  /// New pairs within one grid: each cell with itself and its 13 forward neighbours.
  void pairs_within(const Grid& g);
  /// New pairs of box a (not in g) with g's boxes: the cells whose lower corners a box of edge <= reach
  /// can have while overlapping a.
  void pairs_against(Proxy* a, const Grid& g, double reach);
  /// The same for a box larger than a cell (a drum body), added in g's id order (as a scan of every box
  /// in id order adds them): the candidates are collected, then sorted.
  void pairs_of_large(Proxy* a, const Grid& g, double reach);

  double cell_m_;                  // coarse cell edge. m
  btOverlappingPairCache* cache_;  // not owned
  std::deque<Proxy> proxies_;      // stable addresses; index = uid - 1
  Grid coarse_, fine_;             // boxes up to the coarse edge, and up to the fine edge (half of it or less)
  std::vector<Proxy*> large_;      // this update's boxes larger than a coarse cell: tested against the cells they reach
  std::vector<std::pair<btBroadphaseProxy*, btBroadphaseProxy*>> stale_;  // scratch: pairs to remove
  std::vector<std::uint32_t> found_;  // scratch: pairs_of_large's new partners (their ranks)
};

}  // namespace millsim
