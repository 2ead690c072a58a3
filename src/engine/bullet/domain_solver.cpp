#include "engine/bullet/domain_solver.h"

#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <exception>
#include <stdexcept>

namespace millsim {
namespace {

// One cache line per thread's residual, two iterations' worth (a thread may still read iteration k's while
// another writes k + 1's, which may be the first of the next pass).
struct alignas(64) Residual {
  btScalar value = 0;
};

/// Makes `a` a view of n elements at p, room for `capacity` (it appends there and never reallocates while it fits).
template <class T>
void view(btAlignedObjectArray<T>& a, T* p, int n, int capacity) {
  a.initializeFromBuffer(capacity > 0 ? p : nullptr, n, capacity);
}

}  // namespace

DomainSolver::DomainSolver(int domains, int threads) : domains_(domains), threads_(threads) {
  if (domains < 1 || threads < 1) throw std::invalid_argument("DomainSolver: domains and threads must be >= 1");
  for (int t = 0; t < threads; ++t) initSolverBody(&zero_bodies_.expandNonInitializing(), nullptr, 0);
  if (domains > 1) {
    manifolds_of_.resize(size_t(domains) + 1);
    for (int d = 0; d <= domains; ++d) shadows_.push_back(std::make_unique<DomainSolver>(1, 1));
    copy_of_.resize(size_t(domains));
    kinematic_tables_.resize(size_t(domains));
  }
}

void DomainSolver::set_team(int team) { team_ = std::clamp(team, 1, threads_); }

void DomainSolver::assign_domains() {
  const int n = m_tmpSolverBodyPool.size();
  body_domain_.assign(size_t(n), -1);
  // Moving bodies only; the rest keep -1.
  btVector3 lo(BT_LARGE_FLOAT, BT_LARGE_FLOAT, BT_LARGE_FLOAT), hi = -lo;
  bool any = false;
  for (int i = 0; i < n; ++i) {
    const btSolverBody& b = m_tmpSolverBodyPool[i];
    if (!b.m_originalBody || b.internalGetInvMass().x() == btScalar(0)) continue;
    body_domain_[size_t(i)] = 0;
    lo.setMin(b.m_worldTransform.getOrigin());
    hi.setMax(b.m_worldTransform.getOrigin());
    any = true;
  }
  if (domains_ == 1 || !any) return;
  // The cut runs across the longer horizontal extent (x is the drum axis, z is up), into slabs of equal body count.
  const int axis = hi.x() - lo.x() >= hi.y() - lo.y() ? 0 : 1;
  keys_.clear();
  for (int i = 0; i < n; ++i)
    if (body_domain_[size_t(i)] == 0) keys_.push_back(double(m_tmpSolverBodyPool[i].m_worldTransform.getOrigin()[axis]));
  std::vector<double> cuts;
  for (int k = 1; k < domains_; ++k) {
    const auto at = keys_.begin() + std::ptrdiff_t(keys_.size() * size_t(k) / size_t(domains_));
    std::nth_element(keys_.begin(), at, keys_.end());
    cuts.push_back(*at);
  }
  std::sort(cuts.begin(), cuts.end());
  for (int i = 0; i < n; ++i) {
    if (body_domain_[size_t(i)] < 0) continue;
    const double x = double(m_tmpSolverBodyPool[i].m_worldTransform.getOrigin()[axis]);
    body_domain_[size_t(i)] = int(std::upper_bound(cuts.begin(), cuts.end(), x) - cuts.begin());
  }
}

int DomainSolver::pair_domain(int a, int b) const {
  const int da = a >= 0 ? body_domain_[size_t(a)] : -1, db = b >= 0 ? body_domain_[size_t(b)] : -1;
  if (da < 0 && db < 0) return domains_;  // no moving body: Bullet's convertContact makes no rows
  if (da < 0) return db;
  if (db < 0 || da == db) return da;
  return domains_;
}

void DomainSolver::convert_domain(int d, const btContactSolverInfo& info) {
  DomainSolver& s = *shadows_[size_t(d)];
  // All shadows see the solver bodies and the drum's copies after them; domains > 0 reach the drum's bodies
  // through their own copies (kinematic_tables_), so that no two threads write one body.
  const int n = m_tmpSolverBodyPool.size();
  view(s.m_tmpSolverBodyPool, &m_tmpSolverBodyPool[0], n, n);
  auto& table = d == 0 || d == domains_ ? m_kinematicBodyUniqueIdToSolverBodyTable : kinematic_tables_[size_t(d)];
  view(s.m_kinematicBodyUniqueIdToSolverBodyTable, table.size() ? &table[0] : nullptr, table.size(), table.size());
  s.m_fixedBodyId = d == 0 || d == domains_ || m_fixedBodyId < 0 ? m_fixedBodyId : copy_of_[size_t(d)][size_t(m_fixedBodyId)];
  for (btPersistentManifold* m : manifolds_of_[size_t(d)]) s.convertContact(m, info);
  // Every body the rows name existed: the shadow made none (it would have had to reallocate its view).
  const bool grew = s.m_tmpSolverBodyPool.size() != n;
  view(s.m_tmpSolverBodyPool, static_cast<btSolverBody*>(nullptr), 0, 0);
  view(s.m_kinematicBodyUniqueIdToSolverBodyTable, static_cast<int*>(nullptr), 0, 0);
  if (grew) throw std::logic_error("DomainSolver: a contact named a body the solver had not converted");
}

void DomainSolver::copy_drum_bodies() {
  // The bodies in no domain (the drum's kinematic bodies, a fixed body), copied once per domain > 0 after
  // the solver bodies; each such domain's table sends the drum's ids to its copies.
  const int n = m_tmpSolverBodyPool.size();
  std::vector<int> still;
  for (int i = 0; i < n; ++i)
    if (body_domain_[size_t(i)] < 0) still.push_back(i);
  const int k = int(still.size());
  m_tmpSolverBodyPool.resizeNoInitialize(n + (domains_ - 1) * k);
  body_domain_.resize(size_t(n + (domains_ - 1) * k), -1);
  for (int d = 1; d < domains_; ++d) {
    auto& copy_of = copy_of_[size_t(d)];
    copy_of.assign(size_t(n), -1);
    for (int j = 0; j < k; ++j) {
      const int to = n + (d - 1) * k + j;
      std::memcpy(static_cast<void*>(&m_tmpSolverBodyPool[to]), &m_tmpSolverBodyPool[still[size_t(j)]], sizeof(btSolverBody));
      copy_of[size_t(still[size_t(j)])] = to;
    }
    const auto& table = m_kinematicBodyUniqueIdToSolverBodyTable;
    auto& mine = kinematic_tables_[size_t(d)];
    mine.resizeNoInitialize(table.size());
    for (int u = 0; u < table.size(); ++u) mine[u] = table[u] >= 0 ? copy_of[size_t(table[u])] : table[u];
  }
}

void DomainSolver::convertContacts(btPersistentManifold** manifolds, int numManifolds, const btContactSolverInfo& info) {
  assign_domains();
  if (domains_ == 1) {
    btSequentialImpulseConstraintSolver::convertContacts(manifolds, numManifolds, info);
    return;
  }
  // The manifolds by domain, in their order; each domain's converted into its shadow's pools by Bullet's
  // convertContact on the team's threads (the result does not depend on which), then the boundary's on this
  // thread.
  // A drum or static body that the world did not hand over with the bodies gets its solver body here, as
  // convertContact would make it, so that no shadow has to.
  for (auto& l : manifolds_of_) l.clear();
  auto id_of = [&](const btCollisionObject* o) {
    if (!o->isStaticOrKinematicObject()) return o->getCompanionId();
    const int id = getOrInitSolverBody(*const_cast<btCollisionObject*>(o), info.m_timeStep);
    body_domain_.resize(size_t(m_tmpSolverBodyPool.size()), -1);  // a body made here is in no domain
    return id;
  };
  for (int m = 0; m < numManifolds; ++m) {
    const int a = id_of(manifolds[m]->getBody0()), b = id_of(manifolds[m]->getBody1());
    manifolds_of_[size_t(pair_domain(a, b))].push_back(manifolds[m]);
  }
  const int n = m_tmpSolverBodyPool.size();
  copy_drum_bodies();
  const int team = std::min(team_, domains_);
  std::exception_ptr failure;
#pragma omp parallel for num_threads(team) schedule(static, 1) if (team > 1)
  for (int d = 0; d < domains_; ++d) {
    try {
      convert_domain(d, info);
    } catch (...) {
#pragma omp critical(millsim_domain_solver)
      failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  convert_domain(domains_, info);
  // The copies stay where the rows name them (the sweeps pass zero bodies for them); the bodies written back are the solver's.
  m_tmpSolverBodyPool.resizeNoInitialize(n);
}

btScalar DomainSolver::solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int numBodies, const btContactSolverInfo& info) {
  const int team = std::min(team_, domains_);
  // The applied impulses into the manifolds (warm starting), then the bodies' velocities and poses: Bullet's
  // write-backs, each row and body on its own, split over the team.
  if (domains_ > 1) {
#pragma omp parallel for num_threads(team) schedule(static, 1) if (team > 1)
    for (int d = 0; d <= domains_; ++d) {
      DomainSolver& s = *shadows_[size_t(d)];
      if (info.m_solverMode & SOLVER_USE_WARMSTARTING) s.writeBackContacts(0, s.m_tmpSolverContactConstraintPool.size(), info);
      s.m_tmpSolverContactConstraintPool.resizeNoInitialize(0);
      s.m_tmpSolverContactFrictionConstraintPool.resizeNoInitialize(0);
      s.m_tmpSolverContactRollingFrictionConstraintPool.resizeNoInitialize(0);
    }
  }
  const int n = m_tmpSolverBodyPool.size();
#pragma omp parallel num_threads(team) if (team > 1)
  {
    const int t = omp_get_thread_num(), k = omp_get_num_threads();
    writeBackBodies(int(long(n) * t / k), int(long(n) * (t + 1) / k), info);
  }
  m_tmpSolverBodyPool.resizeNoInitialize(0);
  return btSequentialImpulseConstraintSolver::solveGroupCacheFriendlyFinish(bodies, numBodies, info);
}

btScalar DomainSolver::solveGroupCacheFriendlySetup(btCollisionObject** bodies, int numBodies, btPersistentManifold** manifolds, int numManifolds,
                                                    btTypedConstraint** constraints, int numConstraints, const btContactSolverInfo& info,
                                                    btIDebugDraw* debugDrawer) {
  if (numConstraints > 0) throw std::logic_error("DomainSolver: joints are not supported (millsim has none)");
  if (info.m_solverMode & (SOLVER_RANDMIZE_ORDER | SOLVER_INTERLEAVE_CONTACT_AND_FRICTION_CONSTRAINTS))
    throw std::logic_error("DomainSolver: only Bullet's default sweep order is supported");
  const btScalar r = btSequentialImpulseConstraintSolver::solveGroupCacheFriendlySetup(bodies, numBodies, manifolds, numManifolds, constraints,
                                                                                      numConstraints, info, debugDrawer);
  if (numManifolds == 0) return r;  // (Bullet's island callback solves once more with nothing)
  auto rows_of = [](const DomainSolver& o) {
    return long(o.m_tmpSolverContactConstraintPool.size()) + o.m_tmpSolverContactFrictionConstraintPool.size() +
           o.m_tmpSolverContactRollingFrictionConstraintPool.size();
  };
  rows_ = boundary_rows_ = 0;
  for (int d = 0; d < domains_; ++d) rows_ += rows_of(owner(d));
  if (domains_ > 1) boundary_rows_ = rows_of(owner(domains_));
  rows_ += boundary_rows_;
  return r;
}

// The loops of btSequentialImpulseConstraintSolver::solveSingleIteration and
// solveGroupCacheFriendlySplitImpulseIterations (Bullet 3.24), over one domain's rows (the order arrays are
// the identity: no SOLVER_RANDMIZE_ORDER).
void DomainSolver::sweep(int d, bool split, btScalar& residual) {
  if (domains_ == 1 && d > 0) return;  // one domain: no boundary
  const int tid = omp_get_thread_num();
  DomainSolver& o = owner(d);
  btConstraintArray& normal = o.m_tmpSolverContactConstraintPool;
  btConstraintArray& friction = o.m_tmpSolverContactFrictionConstraintPool;
  btConstraintArray& rolling = o.m_tmpSolverContactRollingFrictionConstraintPool;
  auto sq_max = [&](btScalar r) { residual = btMax(residual, r * r); };
  if (split) {
    for (int j = 0; j < normal.size(); ++j) {
      const btSolverConstraint& c = normal[j];
      sq_max(resolveSplitPenetrationImpulse(body_for(c.m_solverBodyIdA, tid), body_for(c.m_solverBodyIdB, tid), c));
    }
    return;
  }
  for (int j = 0; j < normal.size(); ++j) {
    const btSolverConstraint& c = normal[j];
    sq_max(m_resolveSingleConstraintRowLowerLimit(body_for(c.m_solverBodyIdA, tid), body_for(c.m_solverBodyIdB, tid), c));
  }
  for (int j = 0; j < friction.size(); ++j) {
    btSolverConstraint& c = friction[j];
    const btScalar total = normal[c.m_frictionIndex].m_appliedImpulse;
    if (total > btScalar(0)) {
      c.m_lowerLimit = -(c.m_friction * total);
      c.m_upperLimit = c.m_friction * total;
      sq_max(m_resolveSingleConstraintRowGeneric(body_for(c.m_solverBodyIdA, tid), body_for(c.m_solverBodyIdB, tid), c));
    }
  }
  for (int j = 0; j < rolling.size(); ++j) {
    btSolverConstraint& c = rolling[j];
    const btScalar total = normal[c.m_frictionIndex].m_appliedImpulse;
    if (total > btScalar(0)) {
      btScalar magnitude = c.m_friction * total;
      if (magnitude > c.m_friction) magnitude = c.m_friction;
      c.m_lowerLimit = -magnitude;
      c.m_upperLimit = magnitude;
      sq_max(m_resolveSingleConstraintRowGeneric(body_for(c.m_solverBodyIdA, tid), body_for(c.m_solverBodyIdB, tid), c));
    }
  }
}

btScalar DomainSolver::solveGroupCacheFriendlyIterations(btCollisionObject**, int, btPersistentManifold**, int, btTypedConstraint**, int,
                                                         const btContactSolverInfo& info, btIDebugDraw*) {
  const int team = std::min(team_, domains_);
  const int iterations = info.m_numIterations;
  std::array<std::vector<Residual>, 2> res;  // [iteration parity][thread; the boundary last]
  for (auto& r : res) r.resize(size_t(team) + 1);
  btScalar last = 0;
  // The split-impulse iterations first (when on), then the velocity iterations, as Bullet's solver; each
  // stops after the iteration whose largest squared residual is at most the threshold, or after the last.
#pragma omp parallel num_threads(team) if (team > 1)
  {
    const int tid = omp_get_thread_num();
    int parity = 0;  // alternates over the iterations of both passes
    for (int pass = info.m_splitImpulse ? 0 : 1; pass < 2; ++pass) {
      const bool split = pass == 0;
      for (int it = 0; it < iterations; ++it) {
        auto& slot = res[size_t(parity)];
        parity ^= 1;
        btScalar mine = 0;
        for (int d = tid; d < domains_; d += team) sweep(d, split, mine);
        slot[size_t(tid)].value = mine;
#pragma omp barrier
#pragma omp master
        {
          btScalar b = 0;
          sweep(domains_, split, b);
          slot[size_t(team)].value = b;
        }
#pragma omp barrier
        btScalar all = 0;
        for (const auto& r : slot) all = btMax(all, r.value);
        if (!split && tid == 0) last = all;
        if (all <= info.m_leastSquaresResidualThreshold || it >= iterations - 1) break;
      }
    }
  }
  m_leastSquaresResidual = last;
  return 0;
}

}  // namespace millsim
