// SortablePairCache: Bullet's hashed pair cache, able to put its pairs in the order of their bodies'
// broadphase ids (which are their creation order: x order, BulletEngine's build_particles). The narrowphase
// walks the pairs in the cache's order, which is the order the pairs were found in: random in space, so each
// pair's two bodies were a cache miss once the bodies outgrew the cache. BulletEngine::step sorts it every
// few steps.
#pragma once

#include <BulletCollision/BroadphaseCollision/btOverlappingPairCache.h>

#include <cstdint>
#include <utility>
#include <vector>

namespace millsim {

class SortablePairCache final : public btHashedOverlappingPairCache {
 public:
  /// The pairs in the order of (proxy 0 id, proxy 1 id), the hash chains rebuilt for the new indices.
  void sort_pairs();

 private:
  /// btHashedOverlappingPairCache::getHash (private there), verbatim.
  static unsigned hash(unsigned id1, unsigned id2);
  std::vector<std::pair<std::uint64_t, int>> keys_;
  std::vector<btBroadphasePair> copy_;
};

}  // namespace millsim
