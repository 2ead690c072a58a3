// DomainSolver (Bullet's sequential impulses swept by spatial domains): with one domain it is Bullet's solver
// bit for bit; with several the state is the same on one thread and on two; several domains sweep another
// order, which changes the last bits but not the pile; and through the engine, a lab run with two domains
// gives one state hash on one thread, on two, and with the adaptive team.
#include <doctest/doctest.h>

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionDispatch/btSimulationIslandManager.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletDynamics/ConstraintSolver/btSequentialImpulseConstraintSolver.h>
#include <BulletDynamics/Dynamics/btDiscreteDynamicsWorld.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "engine/bullet/bullet_library_globals.h"
#include "bullet_defaults.h"
#include "engine/bullet/domain_solver.h"
#include "engine_helpers.h"
#include "run/runner.h"

using namespace millsim;
using namespace millsim::test;

namespace {

/// 400 spheres of two sizes dropped into a box whose floor is a kinematic body sliding sideways (a moving
/// wall, as the drum is), with rolling friction, two friction directions and split impulse, stepped 450 times (0.75 s)
/// with `solver` (team: its threads per step, or 0 for Bullet's solver). Returns every body's pose and
/// velocities, bit for bit, and the pile's mean height.
struct Pile {
  std::vector<float> state;
  double mean_z_m = 0;  // m
};

Pile drop_pile(btSequentialImpulseConstraintSolver& solver, DomainSolver* domains, int team) {
  BulletDefaults defaults;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, -9.81f));
  auto& si = world.getSolverInfo();
  si.m_numIterations = 20;
  si.m_splitImpulse = 1;
  si.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  world.getSimulationIslandManager()->setSplitIslands(false);  // one solve per step, as millsim's world

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  auto add = [&](btCollisionShape* shape, const btVector3& at, btScalar mass) {
    shapes.emplace_back(shape);
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(mass, inertia);
    btRigidBody::btRigidBodyConstructionInfo ci(mass, nullptr, shape, inertia);
    ci.m_startWorldTransform.setIdentity();
    ci.m_startWorldTransform.setOrigin(at);
    ci.m_friction = 0.5f;
    ci.m_restitution = 0.3f;
    ci.m_rollingFriction = mass > 0 ? 0.002f : 0.0f;
    bodies.push_back(std::make_unique<btRigidBody>(ci));
    bodies.back()->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(bodies.back().get());
    return bodies.back().get();
  };
  // The floor (kinematic, moving at 0.2 m/s along x) and four walls of a 0.6 x 0.4 m box.
  btRigidBody* floor = add(new btBoxShape(btVector3(0.5f, 0.4f, 0.05f)), btVector3(0, 0, -0.05f), 0);
  floor->setCollisionFlags(floor->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  floor->setLinearVelocity(btVector3(0.2f, 0, 0));
  add(new btBoxShape(btVector3(0.05f, 0.25f, 0.5f)), btVector3(-0.35f, 0, 0.5f), 0);
  add(new btBoxShape(btVector3(0.05f, 0.25f, 0.5f)), btVector3(0.35f, 0, 0.5f), 0);
  add(new btBoxShape(btVector3(0.4f, 0.05f, 0.5f)), btVector3(0, -0.25f, 0.5f), 0);
  add(new btBoxShape(btVector3(0.4f, 0.05f, 0.5f)), btVector3(0, 0.25f, 0.5f), 0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1, 1);
  const size_t first = bodies.size();
  for (int i = 0; i < 400; ++i) {
    const float r = i % 3 == 0 ? 0.03f : 0.02f;
    add(new btSphereShape(r), btVector3(0.25f * u(rng), 0.15f * u(rng), 0.04f + 0.0015f * float(i)), 1000.0f * 4.19f * r * r * r);
  }
  for (int step = 0; step < 450; ++step) {
    if (domains) domains->set_team(team);
    world.stepSimulation(1.0f / 600, 0, 1.0f / 600);
  }
  Pile p;
  for (size_t i = first; i < bodies.size(); ++i) {
    const btRigidBody& b = *bodies[i];
    const btTransform& t = b.getWorldTransform();
    const btQuaternion q = t.getRotation();
    for (const btVector3& v : {t.getOrigin(), b.getLinearVelocity(), b.getAngularVelocity()})
      for (int k = 0; k < 3; ++k) p.state.push_back(float(v[k]));
    for (int k = 0; k < 4; ++k) p.state.push_back(float(q[k]));
    p.mean_z_m += double(t.getOrigin().z()) / double(bodies.size() - first);
  }
  for (auto& b : bodies) world.removeRigidBody(b.get());
  return p;
}

bool same_bits(const Pile& a, const Pile& b) {
  return a.state.size() == b.state.size() && std::memcmp(a.state.data(), b.state.data(), a.state.size() * sizeof(float)) == 0;
}

}  // namespace

TEST_SUITE("bullet") {
  TEST_CASE("DomainSolver: one domain is Bullet's solver bit for bit; two domains give one state on one thread and on two") {
    btSequentialImpulseConstraintSolver bullet;
    const Pile reference = drop_pile(bullet, nullptr, 0);
    DomainSolver one(1, 2);
    const Pile d1 = drop_pile(one, &one, 2);
    CHECK(same_bits(d1, reference));

    DomainSolver two_a(2, 2), two_b(2, 2), two_c(2, 2);
    const Pile d2_one_thread = drop_pile(two_a, &two_a, 1);
    const Pile d2_two_threads = drop_pile(two_b, &two_b, 2);
    CHECK(same_bits(d2_one_thread, d2_two_threads));
    CHECK(two_b.boundary_rows() < two_b.rows() / 5);  // the cut crosses a small part of the rows
    INFO("rows " << two_b.rows() << ", boundary " << two_b.boundary_rows() << ", mean height " << reference.mean_z_m << " m (Bullet), " << d2_two_threads.mean_z_m << " m (two domains)");
    CHECK(two_b.rows() > 1000);

    // Another Gauss-Seidel order: other bits, the same pile (mean height within 3 mm of Bullet's own, a tenth
    // of the larger spheres' radius).
    const Pile d2 = drop_pile(two_c, &two_c, 2);
    CHECK(same_bits(d2, d2_two_threads));
    CHECK_FALSE(same_bits(d2, reference));
    CHECK(std::abs(d2.mean_z_m - reference.mean_z_m) < 3e-3);
    CHECK(reference.mean_z_m > 0.02);
    CHECK(reference.mean_z_m < 0.2);  // it has settled into a pile, not flown off
  }

  TEST_CASE("engine.bullet.solver_domains = 2: the same state hash on one thread, on two and with the adaptive team") {
    RunOptions o;
    const std::vector<std::string> base = {"run.duration_s=0.3", "run.startup_s=0.1", "run.spinup_s=0.1", "engine.bullet.solver_domains=2"};
    auto with = [&](std::vector<std::string> extra) {
      extra.insert(extra.begin(), base.begin(), base.end());
      return run_scene(lab_short(extra), o).state_hash;
    };
    const std::string one = with({"engine.bullet.threads=1"});
    CHECK(with({"engine.bullet.threads=2", "engine.bullet.thread_policy=\"fixed\""}) == one);
    CHECK(with({"engine.bullet.threads=2", "engine.bullet.thread_policy=\"adaptive\""}) == one);
    // One domain is the default and Bullet's own order (the golden hash pins it): another state than two.
    CHECK(run_scene(lab_short({"run.duration_s=0.3", "run.startup_s=0.1", "run.spinup_s=0.1"}), o).state_hash != one);
  }
}
