#include "engine/bullet/slab_dispatcher.h"

#include <BulletCollision/BroadphaseCollision/btCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionCreateFunc.h>
#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

#include <algorithm>
#include <functional>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>

namespace millsim {

/// Bullet's btSphereSphereCollisionAlgorithm (3.24), whose manifold lives in its slot: the same
/// processCollision, line for line, CLEAR_MANIFOLD as Bullet builds it (no warm start for two spheres).
class SlabDispatcher::SphereSphere final : public btCollisionAlgorithm {
 public:
  SphereSphere(const btCollisionAlgorithmConstructionInfo& ci, SlabDispatcher* slab, Slot* slot, const btCollisionObjectWrapper* w0,
               const btCollisionObjectWrapper* w1)
      : btCollisionAlgorithm(ci), manifold_(slab->new_manifold(slot, w0->getCollisionObject(), w1->getCollisionObject())) {}
  SphereSphere(const SphereSphere&) = default;  // relayout's move: the copy takes over the manifold
  SphereSphere& operator=(const SphereSphere&) = delete;
  ~SphereSphere() override { m_dispatcher->releaseManifold(manifold_); }

  void processCollision(const btCollisionObjectWrapper* col0Wrap, const btCollisionObjectWrapper* col1Wrap, const btDispatcherInfo&,
                        btManifoldResult* resultOut) override {
    resultOut->setPersistentManifold(manifold_);
    const btSphereShape* sphere0 = static_cast<const btSphereShape*>(col0Wrap->getCollisionShape());
    const btSphereShape* sphere1 = static_cast<const btSphereShape*>(col1Wrap->getCollisionShape());
    const btVector3 diff = col0Wrap->getWorldTransform().getOrigin() - col1Wrap->getWorldTransform().getOrigin();
    const btScalar len = diff.length();
    const btScalar radius0 = sphere0->getRadius();
    const btScalar radius1 = sphere1->getRadius();
    manifold_->clearManifold();
    if (len > (radius0 + radius1 + resultOut->m_closestPointDistanceThreshold)) return;  // apart: no contact point
    const btScalar dist = len - (radius0 + radius1);                                      // negative: overlap. m
    btVector3 normalOnSurfaceB(1, 0, 0);
    if (len > SIMD_EPSILON) normalOnSurfaceB = diff / len;
    const btVector3 pos1 = col1Wrap->getWorldTransform().getOrigin() + radius1 * normalOnSurfaceB;  // on B. m
    resultOut->addContactPoint(normalOnSurfaceB, pos1, dist);
  }
  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&, btManifoldResult*) override {
    return btScalar(1);  // as Bullet's: no time of impact for spheres
  }
  void getAllContactManifolds(btManifoldArray& manifoldArray) override {
    manifoldArray.push_back(manifold_);
  }

  btPersistentManifold* manifold_;  // always one (Bullet's may have none: it can be handed a shared one or not)
};

/// One sphere–sphere pair's memory: its algorithm at the slot's start (the pair's m_algorithm points
/// here), then its manifold.
struct SlabDispatcher::Slot {
  alignas(16) unsigned char algorithm[sizeof(SphereSphere)];
  alignas(16) unsigned char manifold[sizeof(btPersistentManifold)];
};

struct SlabDispatcher::CreateFunc final : btCollisionAlgorithmCreateFunc {
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci, const btCollisionObjectWrapper* w0,
                                                 const btCollisionObjectWrapper* w1) override {
    auto* slab = static_cast<SlabDispatcher*>(ci.m_dispatcher1);
    Slot* slot = slab->take_slot();
    return new (slot->algorithm) SphereSphere(ci, slab, slot, w0, w1);
  }
};

namespace {
constexpr std::size_t kBlockSlots = 4096;  // slots per block (~3.7 MB)
}

SlabDispatcher::SlabDispatcher(btCollisionConfiguration* config) : btCollisionDispatcher(config), create_func_(std::make_unique<CreateFunc>()) {
  registerCollisionCreateFunc(SPHERE_SHAPE_PROXYTYPE, SPHERE_SHAPE_PROXYTYPE, create_func_.get());
}

SlabDispatcher::~SlabDispatcher() = default;  // the engine frees every pair's algorithm before (its destructor)

void SlabDispatcher::add_block() {
  blocks_.emplace_back(new Slot[kBlockSlots]);
  const Slot* first = blocks_.back().get();
  by_address_.insert(std::upper_bound(by_address_.begin(), by_address_.end(), std::make_pair(first, std::size_t(0)),
                                      [](const auto& x, const auto& y) { return std::less<const Slot*>()(x.first, y.first); }),
                     {first, blocks_.size() - 1});
  for (std::size_t i = kBlockSlots; i-- > 0;) free_.push_back(&blocks_.back()[i]);  // taken from the back: in address order
}

SlabDispatcher::Slot* SlabDispatcher::take_slot() {
  if (free_.empty()) add_block();
  Slot* s = free_.back();
  free_.pop_back();
  ++in_use_;
  return s;
}

std::size_t SlabDispatcher::capacity() const { return blocks_.size() * kBlockSlots; }
std::size_t SlabDispatcher::block_slots() { return kBlockSlots; }
std::size_t SlabDispatcher::slot_bytes() { return sizeof(Slot); }

SlabDispatcher::Slot* SlabDispatcher::slot_at(std::size_t pos) const { return &blocks_[pos / kBlockSlots][pos % kBlockSlots]; }

std::ptrdiff_t SlabDispatcher::position(const void* p) const {
  const auto* c = static_cast<const Slot*>(p);
  // The last block starting at or before p.
  auto it = std::upper_bound(by_address_.begin(), by_address_.end(), c,
                             [](const Slot* q, const auto& b) { return std::less<const Slot*>()(q, b.first); });
  if (it == by_address_.begin()) return -1;
  --it;
  const auto offset = std::size_t(static_cast<const unsigned char*>(p) - reinterpret_cast<const unsigned char*>(it->first));
  if (offset >= kBlockSlots * sizeof(Slot)) return -1;
  return std::ptrdiff_t(it->second * kBlockSlots + offset / sizeof(Slot));
}

btPersistentManifold* SlabDispatcher::new_manifold(Slot* slot, const btCollisionObject* body0, const btCollisionObject* body1) {
  // btCollisionDispatcher::getNewManifold with the slot's memory.
  const btScalar contactBreakingThreshold =
      (m_dispatcherFlags & btCollisionDispatcher::CD_USE_RELATIVE_CONTACT_BREAKING_THRESHOLD)
          ? btMin(body0->getCollisionShape()->getContactBreakingThreshold(gContactBreakingThreshold),
                  body1->getCollisionShape()->getContactBreakingThreshold(gContactBreakingThreshold))
          : gContactBreakingThreshold;
  const btScalar contactProcessingThreshold = btMin(body0->getContactProcessingThreshold(), body1->getContactProcessingThreshold());
  auto* manifold = new (slot->manifold) btPersistentManifold(body0, body1, 0, contactBreakingThreshold, contactProcessingThreshold);
  manifold->m_index1a = m_manifoldsPtr.size();
  m_manifoldsPtr.push_back(manifold);
  return manifold;
}

void SlabDispatcher::releaseManifold(btPersistentManifold* manifold) {
  if (!owns(manifold)) {
    btCollisionDispatcher::releaseManifold(manifold);
    return;
  }
  // btCollisionDispatcher::releaseManifold but for the memory (the slot's, freed with its algorithm).
  clearManifold(manifold);
  const int findIndex = manifold->m_index1a;
  m_manifoldsPtr.swap(findIndex, m_manifoldsPtr.size() - 1);
  m_manifoldsPtr[findIndex]->m_index1a = findIndex;
  m_manifoldsPtr.pop_back();
  manifold->~btPersistentManifold();
}

void SlabDispatcher::freeCollisionAlgorithm(void* ptr) {
  if (!owns(ptr)) {
    btCollisionDispatcher::freeCollisionAlgorithm(ptr);
    return;
  }
  free_.push_back(static_cast<Slot*>(ptr));
  --in_use_;
}

void SlabDispatcher::relayout(btBroadphasePairArray& pairs) {
  // Item j (the j-th sphere pair of the array) goes to position j. Moved in place, each slot once where
  // the moves form chains (a free position is filled by the item that belongs there, whose old position
  // is then free in turn), and one slot twice per cycle; a second copy of the slab would double its
  // memory (a fresh one each time made the run slower: a page fault every 4 kB).
  if (in_use_ == capacity()) add_block();  // a free position beyond the items, to park one
  occupant_.assign(capacity(), -1);
  where_.clear();
  pair_of_.clear();
  for (int i = 0; i < pairs.size(); ++i) {
    if (!pairs[i].m_algorithm) continue;
    const std::ptrdiff_t p = position(pairs[i].m_algorithm);
    if (p < 0) continue;
    if (where_.size() == in_use_) throw std::logic_error("SlabDispatcher::relayout: more sphere pairs than slots in use");
    occupant_[std::size_t(p)] = std::int32_t(where_.size());
    where_.push_back(std::int32_t(p));
    pair_of_.push_back(i);
  }
  if (where_.size() != in_use_)
    throw std::logic_error("SlabDispatcher::relayout: " + std::to_string(in_use_ - where_.size()) + " slots in use belong to no pair");
  const std::size_t n = in_use_;
  moves_ = cycles_ = 0;

  const auto move = [&](std::int32_t item, std::size_t to) {
    const std::size_t from_pos = std::size_t(where_[std::size_t(item)]);
    btBroadphasePair& pair = pairs[pair_of_[std::size_t(item)]];
    auto* from = static_cast<SphereSphere*>(pair.m_algorithm);
    Slot* dst = slot_at(to);
    auto* m = new (dst->manifold) btPersistentManifold(*from->manifold_);
    auto* copy = new (dst->algorithm) SphereSphere(*from);  // the old one is not destroyed: it would release the manifold
    copy->manifold_ = m;
    m_manifoldsPtr[m->m_index1a] = m;
    pair.m_algorithm = copy;
    occupant_[from_pos] = -1;
    occupant_[to] = item;
    where_[std::size_t(item)] = std::int32_t(to);
    ++moves_;
  };
  const auto chain_from = [&](std::size_t p) {  // p < n is free
    for (;;) {
      const std::size_t src = std::size_t(where_[p]);  // of item p, which belongs at p
      move(std::int32_t(p), p);
      if (src >= n) return;
      p = src;
    }
  };
  for (std::size_t f = 0; f < n; ++f)
    if (occupant_[f] < 0) chain_from(f);
  // Now every position below n is taken, so every one from n on is free; what is misplaced forms cycles.
  for (std::size_t j = 0; j < n; ++j) {
    if (where_[j] == std::int32_t(j)) continue;
    move(occupant_[j], n);  // parked; the chain from j ends by moving it home
    chain_from(j);
    ++cycles_;
  }

  // Keep one block of room beyond the items; the blocks after it are empty.
  const std::size_t keep = std::min(blocks_.size(), (n + kBlockSlots - 1) / kBlockSlots + 1);
  if (keep < blocks_.size()) {
    blocks_.resize(keep);
    by_address_.erase(std::remove_if(by_address_.begin(), by_address_.end(), [&](const auto& b) { return b.second >= keep; }), by_address_.end());
  }
  free_.clear();
  for (std::size_t k = keep * kBlockSlots; k-- > n;) free_.push_back(slot_at(k));
}

}  // namespace millsim
