// GridBroadphase: a uniform-grid broadphase behind Bullet's btBroadphaseInterface, O(1) per body at any
// slice length (docs/bullet.md, "Issue 16").
//
// Bullet's sweep-and-prune keeps the bodies' AABB endpoints sorted on three axes. A mill slice made longer
// along the axis (x) packs ever more endpoints on the y and z axes, so every moving body swaps past a number
// of endpoints proportional to the body count: its cost per body grows with N. This broadphase bins the
// particles' AABBs by their lower corner in cells as large as the largest particle AABB (two overlapping
// boxes then lie in neighbouring cells), and every step
//   1. drops the cached pairs whose AABBs no longer overlap,
//   2. adds the pairs that overlap now and did not at the last step (grid neighbours for particle boxes;
//      the few larger boxes, the drum's shell segments and end walls, against every box).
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

#include <cstdint>
#include <deque>
#include <vector>

namespace millsim {

class GridBroadphase final : public btBroadphaseInterface {
 public:
  /// cell_m: the cell edge, at least the largest AABB edge of the boxes that should go in the grid (larger
  /// boxes are tested against every box instead). m. `cache` is the pair cache to fill (not owned).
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

  /// Grid cells in use at the last update (for tests and diagnostics).
  std::size_t cell_count() const { return cell_start_.empty() ? 0 : cell_start_.size() - 1; }
  /// Boxes tested against every box at the last update (larger than a cell on some axis).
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
  /// Adds the pair if the two boxes overlap now and did not at the last update.
  void add_if_new(Proxy* a, Proxy* b);
  void bin_small();

  double cell_m_;                          // cell edge. m
  btOverlappingPairCache* cache_;          // not owned
  std::deque<Proxy> proxies_;              // stable addresses; index = uid - 1
  std::vector<Proxy*> small_, large_;      // this update's grid boxes and the boxes tested against all
  std::vector<std::uint32_t> cell_start_;  // grid: small_ sorted by cell, cell k holds [cell_start_[k], cell_start_[k + 1])
  std::vector<std::uint32_t> cell_of_;     // scratch: each small box's cell
  std::vector<Proxy*> sorted_;             // scratch: small_ in cell order
  std::vector<std::uint32_t> fill_;        // scratch: each cell's next free slot in sorted_
  std::vector<std::pair<btBroadphaseProxy*, btBroadphaseProxy*>> stale_;  // scratch: pairs to remove
  int nx_ = 0, ny_ = 0, nz_ = 0;           // grid dimensions, cells
};

}  // namespace millsim
