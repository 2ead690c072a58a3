#include "engine/slab_dispatcher.h"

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
  ~SphereSphere() override {
    if (manifold_) m_dispatcher->releaseManifold(manifold_);
  }

  void processCollision(const btCollisionObjectWrapper* col0Wrap, const btCollisionObjectWrapper* col1Wrap, const btDispatcherInfo&,
                        btManifoldResult* resultOut) override {
    if (!manifold_) return;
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
    if (manifold_) manifoldArray.push_back(manifold_);
  }

  btPersistentManifold* manifold_;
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
constexpr std::size_t kBlockSlots = 4096;  // slots per block while the slab grows between relayouts (~3.6 MB)
}

SlabDispatcher::SlabDispatcher(btCollisionConfiguration* config) : btCollisionDispatcher(config), create_func_(std::make_unique<CreateFunc>()) {
  registerCollisionCreateFunc(SPHERE_SHAPE_PROXYTYPE, SPHERE_SHAPE_PROXYTYPE, create_func_.get());
}

SlabDispatcher::~SlabDispatcher() = default;  // the engine frees every pair's algorithm before (its destructor)

void SlabDispatcher::add_block(std::size_t slots) {
  Block b;
  b.slots.reset(new Slot[slots]);
  b.count = slots;
  for (std::size_t i = slots; i-- > 0;) free_.push_back(&b.slots[i]);  // taken from the back: in address order
  blocks_.push_back(std::move(b));
  std::sort(blocks_.begin(), blocks_.end(), [](const Block& x, const Block& y) { return std::less<const Slot*>()(x.slots.get(), y.slots.get()); });
}

SlabDispatcher::Slot* SlabDispatcher::take_slot() {
  if (free_.empty()) add_block(kBlockSlots);
  Slot* s = free_.back();
  free_.pop_back();
  ++in_use_;
  return s;
}

bool SlabDispatcher::owns(const void* p) const {
  const auto* s = static_cast<const Slot*>(p);
  // The last block starting at or before p.
  auto it = std::upper_bound(blocks_.begin(), blocks_.end(), s, [](const Slot* q, const Block& b) { return std::less<const Slot*>()(q, b.slots.get()); });
  if (it == blocks_.begin()) return false;
  --it;
  return std::less<const Slot*>()(s, it->slots.get() + it->count);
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
  // The new slots: the live ones, and a block's worth of room for the pairs that begin before the next
  // relayout. The memory of the last layout is kept for the next one: a fresh 200 MB (64 000 balls) each
  // time would be a page fault every 4 kB.
  const std::size_t need = in_use_ + kBlockSlots;
  Block fresh = std::exchange(spare_, Block{});
  if (fresh.count < need) {
    fresh.count = need + need / 8;
    fresh.slots.reset(new Slot[fresh.count]);
  }
  std::size_t moved = 0;
  for (int i = 0; i < pairs.size(); ++i) {
    btCollisionAlgorithm* a = pairs[i].m_algorithm;
    if (!a || !owns(a)) continue;
    if (moved == in_use_) throw std::logic_error("SlabDispatcher::relayout: more sphere pairs than slots in use");
    auto* from = static_cast<SphereSphere*>(a);
    Slot* to = &fresh.slots[moved++];
    auto* m = new (to->manifold) btPersistentManifold(*from->manifold_);
    auto* copy = new (to->algorithm) SphereSphere(*from);  // the old one is not destroyed: it would release the manifold
    copy->manifold_ = m;
    m_manifoldsPtr[m->m_index1a] = m;
    pairs[i].m_algorithm = copy;
  }
  if (moved != in_use_)
    throw std::logic_error("SlabDispatcher::relayout: " + std::to_string(in_use_ - moved) + " slots in use belong to no pair");
  free_.clear();
  for (std::size_t k = fresh.count; k-- > moved;) free_.push_back(&fresh.slots[k]);
  // The largest old block is the next relayout's memory; the others go.
  for (Block& b : blocks_)
    if (b.count > spare_.count) spare_ = std::move(b);
  blocks_.clear();
  blocks_.push_back(std::move(fresh));
}

}  // namespace millsim
