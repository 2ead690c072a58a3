// DomainSolver: Bullet's sequential-impulse solver with its sweeps split into spatial domains, so that the
// domains' rows can be swept on threads of their own and the result does not depend on how many.
//
// Bullet's projected Gauss-Seidel sweeps every contact row in turn, each row reading and writing the velocity
// changes of its two bodies. Rows that share no moving body commute: swept in either order they give the same
// numbers to the bit. This solver cuts the charge, at every step, into `domains` slabs of equal moving-body
// count along its longer horizontal extent (the drum axis x or the horizontal y). A manifold whose moving
// bodies lie in one slab is that slab's; one joining two slabs is a boundary manifold. Each slab's manifolds
// are converted into rows (Bullet's convertContact, into the pools of a shadow solver of the slab) on a
// thread of their own, then the boundary's on one thread. Each iteration sweeps every slab's rows (normal
// rows, then friction, then rolling friction, each in Bullet's order), the slabs on as many threads as the
// step is given, then the boundary rows on one thread. The split-impulse iterations are split the same way.
// Kinematic and fixed bodies (the drum) take part in rows of every slab: their velocity changes stay +0 (no
// inverse mass), so the sweeps pass each thread's own zero body in their place, and the conversions of slabs
// after the first write their (+0) warm start into copies: no two threads write one body.
//
// Consequences, each checked by a test (tests/engine/test_bullet_domains.cpp):
//  - one domain sweeps exactly Bullet's order: the same state as btSequentialImpulseConstraintSolver, bit for bit;
//  - with d domains the state is the same on any number of threads (the team may change from step to step);
//  - d domains sweep another Gauss-Seidel order than one: another state, the same pile within the noise
//    (docs/bullet.md, "Bullet on two threads", has the paper scene's crosscheck).
// Bodies in and out (convertBodies, the write-back) are Bullet's own; the bodies' write-back is split over the team.
#pragma once

#include <BulletDynamics/ConstraintSolver/btSequentialImpulseConstraintSolver.h>

#include <memory>
#include <vector>

namespace millsim {

class DomainSolver final : public btSequentialImpulseConstraintSolver {
 public:
  /// domains >= 1: the slabs the rows are split into (fixes the result); threads: the most a step may use.
  DomainSolver(int domains, int threads);

  /// Threads for the next solve (1 ... threads): the state does not depend on it.
  void set_team(int team);
  int domains() const { return domains_; }
  /// Rows of the last solve that had contacts: all contact rows (normal, friction, rolling) and the boundary rows among them.
  long rows() const { return rows_; }
  long boundary_rows() const { return boundary_rows_; }

 protected:
  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int numBodies, btPersistentManifold** manifolds, int numManifolds,
                                        btTypedConstraint** constraints, int numConstraints, const btContactSolverInfo& info,
                                        btIDebugDraw* debugDrawer) override;
  /// The contact rows by domain: each domain's manifolds converted by Bullet's convertContact on a thread of
  /// its own into its shadow's pools, then the boundary's manifolds on one thread.
  void convertContacts(btPersistentManifold** manifolds, int numManifolds, const btContactSolverInfo& info) override;
  /// Bullet's write-back, the contacts by domain and the bodies split over the team.
  btScalar solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int numBodies, const btContactSolverInfo& info) override;
  btScalar solveGroupCacheFriendlyIterations(btCollisionObject** bodies, int numBodies, btPersistentManifold** manifolds, int numManifolds,
                                             btTypedConstraint** constraints, int numConstraints, const btContactSolverInfo& info,
                                             btIDebugDraw* debugDrawer) override;

 private:
  /// Which domain each solver body belongs to (-1: kinematic or fixed, in no domain), from its position.
  void assign_domains();
  /// The domain of a row or manifold joining solver bodies a and b (-1: not a moving body): theirs, or
  /// `domains_` (the boundary) when they differ.
  int pair_domain(int a, int b) const;
  /// Converts the manifolds of list `d` (a domain or the boundary) into shadow d's pools.
  void convert_domain(int d, const btContactSolverInfo& info);
  /// The drum's solver bodies copied for each domain > 0 (copy_of_, kinematic_tables_), after the solver bodies.
  void copy_drum_bodies();
  /// One domain's (or the boundary's) sweep of the split-impulse (split = true) or the velocity rows.
  void sweep(int d, bool split, btScalar& residual);
  /// The solver holding domain d's rows: this one with one domain, else shadow d.
  DomainSolver& owner(int d) { return domains_ == 1 ? *this : *shadows_[size_t(d)]; }
  const DomainSolver& owner(int d) const { return domains_ == 1 ? *this : *shadows_[size_t(d)]; }
  /// The solver body to pass for id on thread tid: the body itself, or for a kinematic or fixed body the
  /// thread's zero body (whose velocity changes, like theirs, stay +0: it reads the same).
  btSolverBody& body_for(int id, int tid) { return body_domain_[size_t(id)] < 0 ? zero_bodies_[tid] : m_tmpSolverBodyPool[id]; }

  int domains_ = 1;
  int threads_ = 1;
  int team_ = 1;
  std::vector<int> body_domain_;                    // by solver body (the drum's copies included)
  btAlignedObjectArray<btSolverBody> zero_bodies_;  // one per thread: a kinematic body's stand-in
  // Domains > 1: the manifolds of each domain and the boundary, and the solvers that convert them and hold
  // their rows (shadows_[d]; those of domains > 0 write the drum's bodies' velocity changes, +0, into copies).
  std::vector<std::vector<btPersistentManifold*>> manifolds_of_;
  std::vector<std::unique_ptr<DomainSolver>> shadows_;
  std::vector<std::vector<int>> copy_of_;                    // by domain > 0: solver body id -> its copy's id (-1: a moving body)
  std::vector<btAlignedObjectArray<int>> kinematic_tables_;  // by domain > 0: Bullet's kinematic table, to the copies
  std::vector<double> keys_;  // assign_domains' scratch. m
  long rows_ = 0, boundary_rows_ = 0;
};

}  // namespace millsim
