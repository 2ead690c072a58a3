// SlabDispatcher: Bullet's collision dispatcher with the sphere–sphere contacts laid out in memory in the
// pair cache's order (docs/bullet.md, "The contact slab").
//
// Bullet gives every broadphase pair a collision algorithm and, for two spheres, a persistent manifold
// (~0.9 kB with its four contact points), each allocated on its own when the pair appears: after a few
// hundred steps their addresses are random. The engine sorts the pairs and the manifolds by their bodies
// (x order) every few steps, but the narrowphase (each pair's algorithm and manifold), the solver's setup
// (each manifold's points) and the engine's contact read-out then still jump through memory: at 16 000
// balls ~70 000 manifolds (62 MB), each a cache miss three times a step, and the sphere algorithm's share
// of a run grows with the charge (the profile: docs/bullet.md, "The contact slab").
//
// This dispatcher keeps the algorithm of every sphere–sphere pair and the manifold it owns together in one
// slot of a slab of its own, and relayout() moves the slots, in place, into the order of the pair array
// (after the engine sorted it): the narrowphase and the solver then walk them in address order. The algorithm
// computes exactly what Bullet's btSphereSphereCollisionAlgorithm does (its code, verbatim), the manifolds
// are created with the same thresholds, and the dispatcher's manifold array changes in the same way when
// one is released: a run gives the same state, bit for bit. Every other pair (a ball against a shell
// segment's compound, whose child algorithms own their manifolds) is left to Bullet's own allocation.
#pragma once

#include <BulletCollision/BroadphaseCollision/btOverlappingPairCache.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>

#include <cstddef>
#include <cstdint>
#include <utility>
#include <memory>
#include <vector>

namespace millsim {

class SlabDispatcher final : public btCollisionDispatcher {
 public:
  /// Registers the slab's sphere–sphere algorithm with the dispatcher (for contact points; closest-point
  /// queries keep Bullet's).
  explicit SlabDispatcher(btCollisionConfiguration* config);
  ~SlabDispatcher() override;
  SlabDispatcher(const SlabDispatcher&) = delete;
  SlabDispatcher& operator=(const SlabDispatcher&) = delete;

  /// Releases a manifold as btCollisionDispatcher does (the same swap with the last one in the manifold
  /// array); a slot's manifold keeps its memory until the slot's algorithm is freed.
  void releaseManifold(btPersistentManifold* manifold) override;
  void freeCollisionAlgorithm(void* ptr) override;

  /// Moves the slots of the pairs in `pairs`, in place, to the slab's first positions in the order of the
  /// array, and points the pairs, the algorithms and the dispatcher's manifold array at their new places;
  /// frees the blocks beyond the next one. Every live slot belongs to one pair of the array (throws
  /// std::logic_error otherwise: the slab would leak).
  void relayout(btBroadphasePairArray& pairs);

  /// Slots in use (= sphere–sphere pairs with an algorithm).
  std::size_t slots_in_use() const { return in_use_; }
  /// The last relayout's slot copies and the cycles among them (each cycle costs one copy more).
  std::size_t last_moves() const { return moves_; }
  std::size_t last_cycles() const { return cycles_; }
  /// Slots the slab holds, used or free, in blocks of block_slots() slots of slot_bytes() each.
  std::size_t capacity() const;
  static std::size_t block_slots();
  static std::size_t slot_bytes();

  struct Slot;
  class SphereSphere;
  struct CreateFunc;

 private:
  friend class SphereSphere;
  friend struct CreateFunc;
  Slot* take_slot();
  /// The slot's position in the slab (blocks in creation order, kBlockSlots each), or -1 if p is in no block.
  std::ptrdiff_t position(const void* p) const;
  bool owns(const void* p) const { return position(p) >= 0; }
  Slot* slot_at(std::size_t pos) const;
  /// A new manifold for bodies b0, b1 in `slot`, added to the manifold array as getNewManifold adds one.
  btPersistentManifold* new_manifold(Slot* slot, const btCollisionObject* b0, const btCollisionObject* b1);
  void add_block();

  std::vector<std::unique_ptr<Slot[]>> blocks_;                 // kBlockSlots each, in creation order
  std::vector<std::pair<const Slot*, std::size_t>> by_address_;  // (block start, block number), sorted
  std::vector<Slot*> free_;                                     // free slots, the next one taken at the back
  std::size_t in_use_ = 0, moves_ = 0, cycles_ = 0;
  std::unique_ptr<CreateFunc> create_func_;
  // relayout's scratch: each pair's slot position, the pair index behind each, the item at each position
  std::vector<std::int32_t> where_, pair_of_, occupant_;
};

}  // namespace millsim
