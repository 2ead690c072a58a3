// SlabDispatcher (Bullet's dispatcher with the sphere pairs' algorithms and manifolds in a slab laid out in
// pair order): a Bullet world stepped with it gives the state Bullet's own dispatcher gives, bit for bit,
// while pairs come and go and the slab is relaid every few steps; after a relayout the slots follow the
// pair array in address order; the slab holds exactly the sphere–sphere pairs.
#include <doctest/doctest.h>

#include <BulletCollision/BroadphaseCollision/btCollisionAlgorithm.h>
#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/ConstraintSolver/btSequentialImpulseConstraintSolver.h>
#include <BulletDynamics/Dynamics/btDiscreteDynamicsWorld.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "engine/bullet/bullet_library_globals.h"
#include "bullet_defaults.h"
#include "engine/bullet/slab_dispatcher.h"

using namespace millsim;
using millsim::test::BulletDefaults;

namespace {

/// Spheres of three sizes dropped in a square box of four planes on a floor, all of them moving, half of
/// them pushed apart again at step 150: sphere pairs begin and end throughout.
struct BoxOfSpheres {
  btDefaultCollisionConfiguration config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;  // spheres first, then the planes

  explicit BoxOfSpheres(bool slab) {
    if (slab)
      dispatcher = std::make_unique<SlabDispatcher>(&config);
    else
      dispatcher = std::make_unique<btCollisionDispatcher>(&config);
    world = std::make_unique<btDiscreteDynamicsWorld>(dispatcher.get(), &broadphase, &solver, &config);
    world->setGravity(btVector3(0, 0, -9.81f));
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-0.25f, 0.25f);
    const float radii[3] = {0.02f, 0.025f, 0.03f};  // m
    for (float r : radii) shapes.push_back(std::make_unique<btSphereShape>(r));
    for (int i = 0; i < 400; ++i) {
      btCollisionShape* s = shapes[size_t(i % 3)].get();
      btVector3 inertia;
      s->calculateLocalInertia(1.0f, inertia);
      btRigidBody::btRigidBodyConstructionInfo ci(1.0f, nullptr, s, inertia);
      ci.m_startWorldTransform.setIdentity();
      ci.m_startWorldTransform.setOrigin(btVector3(u(rng), u(rng), 0.05f + 0.004f * float(i)));
      ci.m_restitution = 0.3f;
      ci.m_friction = 0.4f;
      add(std::make_unique<btRigidBody>(ci));
    }
    const btVector3 normals[5] = {{0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
    for (const btVector3& n : normals) {
      shapes.push_back(std::make_unique<btStaticPlaneShape>(n, n.z() > 0 ? 0.0f : -0.3f));
      btRigidBody::btRigidBodyConstructionInfo ci(0.0f, nullptr, shapes.back().get());
      ci.m_friction = 0.5f;
      add(std::make_unique<btRigidBody>(ci));
    }
  }
  ~BoxOfSpheres() {
    for (auto& b : bodies) world->removeRigidBody(b.get());
  }
  void add(std::unique_ptr<btRigidBody> b) {
    b->setActivationState(DISABLE_DEACTIVATION);
    world->addRigidBody(b.get());
    bodies.push_back(std::move(b));
  }
  void step(int k) {
    if (k == 150)
      for (int i = 0; i < 400; i += 2) bodies[size_t(i)]->setLinearVelocity(btVector3(0, 0, 3.0f));
    world->stepSimulation(1.0f / 1000, 0, 1.0f / 1000);
  }
  btBroadphasePairArray& pairs() { return broadphase.getOverlappingPairCache()->getOverlappingPairArray(); }
};

bool both_spheres(const btBroadphasePair& p) {
  return static_cast<const btCollisionObject*>(p.m_pProxy0->m_clientObject)->getCollisionShape()->getShapeType() == SPHERE_SHAPE_PROXYTYPE &&
         static_cast<const btCollisionObject*>(p.m_pProxy1->m_clientObject)->getCollisionShape()->getShapeType() == SPHERE_SHAPE_PROXYTYPE;
}

/// The sphere pairs' slots follow the pair array: each the next slot of its block (a block is
/// SlabDispatcher::block_slots() slots; blocks lie anywhere), the manifold right behind its algorithm and
/// at its place in the dispatcher's manifold array.
void check_pair_order(const btBroadphasePairArray& pa, const SlabDispatcher& slab) {
  const char* last = nullptr;
  size_t jumps = 0, seen = 0;
  for (int i = 0; i < pa.size(); ++i) {
    if (!pa[i].m_algorithm || !both_spheres(pa[i])) continue;
    const char* here = reinterpret_cast<const char*>(pa[i].m_algorithm);
    if (last && here != last + SlabDispatcher::slot_bytes()) ++jumps;
    last = here;
    ++seen;
    btManifoldArray m;
    pa[i].m_algorithm->getAllContactManifolds(m);
    REQUIRE(m.size() == 1);
    REQUIRE(reinterpret_cast<const char*>(m[0]) > here);
    REQUIRE(reinterpret_cast<const char*>(m[0]) - here < 64);
    REQUIRE(slab.getManifoldByIndexInternal(m[0]->m_index1a) == m[0]);
  }
  REQUIRE(seen == slab.slots_in_use());
  REQUIRE(jumps <= seen / SlabDispatcher::block_slots());
}


}  // namespace

TEST_SUITE("bullet") {
  TEST_CASE("slab dispatcher: the same state as Bullet's dispatcher bit for bit, the slots in pair order after each relayout") {
    const BulletDefaults defaults;
    BoxOfSpheres plain(false), slabbed(true);
    auto& slab = static_cast<SlabDispatcher&>(*slabbed.dispatcher);
    size_t most_pairs = 0, relayouts_checked = 0;
    for (int k = 0; k < 400; ++k) {
      plain.step(k);
      slabbed.step(k);
      size_t sphere_pairs = 0;
      const btBroadphasePairArray& pa = slabbed.pairs();
      for (int i = 0; i < pa.size(); ++i) sphere_pairs += (pa[i].m_algorithm && both_spheres(pa[i])) ? 1 : 0;
      REQUIRE(slab.slots_in_use() == sphere_pairs);
      most_pairs = std::max(most_pairs, sphere_pairs);
      if (k % 8 == 7) {
        slab.relayout(slabbed.pairs());
        check_pair_order(pa, slab);
        ++relayouts_checked;
      }
      if (k == 200) {
        // The pairs in a random order: the relayout's moves now form cycles. Then back to the cache's own
        // order (its hash chains index the array) and relaid again before the next step.
        btBroadphasePairArray& arr = slabbed.pairs();
        std::vector<btBroadphasePair> kept(arr.size());
        std::vector<int> perm(size_t(arr.size()));
        for (int i = 0; i < arr.size(); ++i) kept[size_t(i)] = arr[i], perm[size_t(i)] = i;
        std::shuffle(perm.begin(), perm.end(), std::mt19937(3));
        for (int i = 0; i < arr.size(); ++i) arr[i] = kept[size_t(perm[size_t(i)])];
        slab.relayout(arr);
        CHECK(slab.last_cycles() >= 3);  // a random order of m pairs has ~ln m cycles
        CHECK(slab.last_moves() > slab.slots_in_use() / 2);
        check_pair_order(arr, slab);
        for (int i = 0; i < arr.size(); ++i) kept[size_t(perm[size_t(i)])] = arr[i];
        for (int i = 0; i < arr.size(); ++i) arr[i] = kept[size_t(i)];
        slab.relayout(arr);
      }
      // As many manifolds as Bullet's dispatcher keeps (the final state below checks what they did).
      REQUIRE(plain.dispatcher->getNumManifolds() == slabbed.dispatcher->getNumManifolds());
    }
    CHECK(most_pairs > 500);
    CHECK(relayouts_checked == 50);
    CHECK(slab.slots_in_use() < most_pairs);  // pairs ended after the push at step 150
    // The slab shrank with them: one block of room beyond the pairs.
    slab.relayout(slabbed.pairs());
    CHECK(slab.capacity() <= slab.slots_in_use() + 2 * SlabDispatcher::block_slots());
    for (size_t i = 0; i < 400; ++i) {
      const btTransform& a = plain.bodies[i]->getWorldTransform();
      const btTransform& b = slabbed.bodies[i]->getWorldTransform();
      INFO("sphere " << i);
      CHECK(std::memcmp(&a.getOrigin(), &b.getOrigin(), sizeof(btVector3)) == 0);
      CHECK(std::memcmp(&plain.bodies[i]->getLinearVelocity(), &slabbed.bodies[i]->getLinearVelocity(), sizeof(btVector3)) == 0);
      CHECK(std::memcmp(&plain.bodies[i]->getAngularVelocity(), &slabbed.bodies[i]->getAngularVelocity(), sizeof(btVector3)) == 0);
    }
  }
}
