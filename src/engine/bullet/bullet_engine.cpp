#include "engine/bullet/bullet_engine.h"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionDispatch/btSimulationIslandManager.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <sstream>
#include <tuple>

#include <omp.h>

#include "engine/bullet/bullet_library_globals.h"
#include "engine/bullet/bullet_liner_mesh.h"
#include "engine/bullet/domain_solver.h"
#include "engine/drum_geometry.h"
#include "engine/bullet/grid_broadphase.h"
#include "engine/frame_totals.h"
#include "engine/team_tuner.h"
#include "engine/bullet/slab_dispatcher.h"
#include "engine/bullet/sortable_pair_cache.h"
#include "scene/automatic_values.h"

namespace millsim {
namespace {

// Steps between two sorts of the pair cache and the manifolds into x order (BulletEngine::step).
constexpr long kSortEvery = 8;

// User indices of collision objects: species for particles, these for drum walls.
constexpr int kShellIndex = 2;
constexpr int kEndIndex = 3;

/// What Bullet's callbacks need of one engine, held by that engine: the pair coefficients by (user index,
/// user index) and the restitution correction below. Every body points at its world's table (user
/// pointer), so two engines of one process each call back with their own.
struct MaterialTable {
  std::array<std::array<PairCoefficients, 4>, 4> pair{};
  double impact_speed_m_s = 0.05;                  // restitution applies above this approach speed. m/s
  double erp_per_dt = 0;                           // erp / dt. 1/s
  btScalar split_threshold_m = btScalar(-0.002);  // Bullet's split threshold: deeper penetrations get no velocity push. m
  btScalar linear_slop_m = 0;                      // Bullet's linear slop. m
};

const PairCoefficients& lookup(const btCollisionObject* a, const btCollisionObject* b) {
  const auto* t = static_cast<const MaterialTable*>(a->getUserPointer());
  return t->pair[a->getUserIndex()][b->getUserIndex()];
}
// Combine callbacks: a pair gets exactly the scene's value for its pair type (Bullet's default is the product).
btScalar combined_friction(const btCollisionObject* a, const btCollisionObject* b) { return btScalar(lookup(a, b).friction); }
btScalar combined_restitution(const btCollisionObject* a, const btCollisionObject* b) { return btScalar(lookup(a, b).restitution); }
btScalar combined_rolling(const btCollisionObject* a, const btCollisionObject* b) { return btScalar(lookup(a, b).rolling_friction_m); }
btScalar combined_spinning(const btCollisionObject*, const btCollisionObject*) { return 0; }

// Restitution that means what the scene says. For a contact that approaches faster than the impact
// threshold, Bullet's target separation speed is e v plus the Baumgarte push erp p / dt of its
// penetration p (up to v dt on the first contact step) when p is shallower than the split threshold,
// which made e too large by up to erp (deeper ones go to split impulse, which adds no speed). The push
// is kept (a deep bed needs it to stay up) and the contact's restitution is lowered by the same amount,
// e' = e - erp p / (v dt), so that it separates at e v. The settings are the engine's (its MaterialTable).
bool on_contact_added(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int part0, int index0, const btCollisionObjectWrapper* w1, int part1,
                      int index1) {
  adjust_mesh_contact(cp, w0, part0, index0, w1, part1, index1);  // a mesh liner's seams (bullet_liner_mesh.h)
  const auto& t = *static_cast<const MaterialTable*>(w0->getCollisionObject()->getUserPointer());
  const btRigidBody* a = btRigidBody::upcast(w0->getCollisionObject());
  const btRigidBody* b = btRigidBody::upcast(w1->getCollisionObject());
  btVector3 va(0, 0, 0), vb(0, 0, 0);
  if (a) va = a->getVelocityInLocalPoint(cp.getPositionWorldOnA() - a->getWorldTransform().getOrigin());
  if (b) vb = b->getVelocityInLocalPoint(cp.getPositionWorldOnB() - b->getWorldTransform().getOrigin());
  // normalWorldOnB points from B to A: a negative normal relative velocity of A is an approach.
  const double approach = -double(cp.m_normalWorldOnB.dot(va - vb));
  // The same test as Bullet's solver: Baumgarte acts when distance + slop lies between the split threshold and 0.
  const btScalar penetration = cp.getDistance() + t.linear_slop_m;
  const double depth = -double(penetration);
  if (approach > t.impact_speed_m_s && penetration < 0 && penetration > t.split_threshold_m)
    cp.m_combinedRestitution = btScalar(std::max(0.0, double(cp.m_combinedRestitution) - t.erp_per_dt * depth / approach));
  return false;
}

inline Eigen::Vector3d to_eigen(const btVector3& v) { return {double(v.x()), double(v.y()), double(v.z())}; }
inline btVector3 to_bt(const Eigen::Vector3d& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }

btTransform drum_transform(double phi) {
  btTransform t;
  t.setIdentity();
  t.setRotation(btQuaternion(btVector3(1, 0, 0), btScalar(-phi)));
  return t;
}

/// Motion state of a drum body: the pose at the drum angle the engine sets before each step.
/// Bullet reads it in saveKinematicState() and derives the body's velocity from the change of pose, which
/// set_drum_velocity() then replaces by the exact omega (drum_velocity = "exact").
struct DrumMotionState final : btMotionState {
  double phi = 0;    // drum angle at the end of the step. rad
  double omega = 0;  // drum angular speed over the step (magnitude; the vector is (-omega, 0, 0)). rad/s
  void getWorldTransform(btTransform& t) const override { t = drum_transform(phi); }
  void setWorldTransform(const btTransform&) override {}
};

/// The world millsim steps: all bodies one island, no sleeping. Bullet's island manager still ran a
/// union-find over every pair, sorted every body by island (O(N log N)) and walked every manifold each step,
/// only to hand the solver, with setSplitIslands(false), all bodies and all manifolds in the world's and the
/// dispatcher's order: a cost that grows per body with the charge (each pair a cache miss; its share of a step:
/// docs/bullet.md, "Where the time goes").
/// This world hands them over directly; the solver sees the same bodies and manifolds in the same order.
/// Valid only with no constraints and every body DISABLE_DEACTIVATION (both true here).
class OneIslandWorld final : public btDiscreteDynamicsWorld {
 public:
  using btDiscreteDynamicsWorld::btDiscreteDynamicsWorld;
  void calculateSimulationIslands() override {}
  void solveConstraints(btContactSolverInfo& info) override {
    btCollisionObjectArray& bodies = getCollisionObjectArray();
    btDispatcher* d = getDispatcher();
    m_constraintSolver->prepareSolve(bodies.size(), d->getNumManifolds());
    if (bodies.size() > 0)
      m_constraintSolver->solveGroup(&bodies[0], bodies.size(), d->getInternalManifoldPointer(), d->getNumManifolds(), nullptr, 0, info,
                                     m_debugDrawer, d);
    m_constraintSolver->allSolved(info, m_debugDrawer);
  }
};

/// A touching contact point for the impact count: the two bodies (world array indices, lower first) and the
/// child shapes of each (a shell segment is a compound of boxes: each box is a wall of its own, as in DEM).
struct TouchKey {
  std::int32_t a, b, part_a, part_b;
  bool operator<(const TouchKey& o) const { return std::tie(a, b, part_a, part_b) < std::tie(o.a, o.b, o.part_a, o.part_b); }
  bool operator==(const TouchKey& o) const { return a == o.a && b == o.b && part_a == o.part_a && part_b == o.part_b; }
};

}  // namespace

struct BulletEngine::Impl {
  const Scene& scene;
  DrumGeometry geo;
  double dt = 0;
  int iterations = 10;
  std::string dt_rule;
  MaterialTable materials;
  // This engine's values of the Bullet library's globals: set when it builds its world, restores and before
  // every step (use_library_globals), so engines of one process never share settings.
  BulletLibraryGlobals library{combined_friction, combined_restitution, combined_rolling, combined_spinning, on_contact_added, 0, 0};
  void use_library_globals() const { library.apply(); }

  btDefaultCollisionConfiguration config;
  std::unique_ptr<SlabDispatcher> dispatcher;  // the sphere pairs' contacts in pair order (relayout)
  std::unique_ptr<SortablePairCache> pair_cache;  // the broadphase's (it does not own it)
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<DomainSolver> solver;  // Bullet's sequential impulses, swept by domains (engine.bullet.solver_domains)
  TeamTuner tuner{1, false};              // threads of the solver's next sweeps (engine.bullet.threads, thread_policy)
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> particles;                         // by particle index
  std::vector<int> world_order;                                                // particle indices in the order the bodies were created
  std::vector<std::pair<std::uint64_t, btPersistentManifold*>> manifold_keys;  // sort_manifolds' scratch
  std::vector<std::unique_ptr<btRigidBody>> drum;                              // shell segments, then the two end walls
  std::vector<BulletMeshPart> mesh_parts;                                      // a mesh liner's segments (their user index 3)
  DrumMotionState drum_state;                                                  // shared by all drum bodies
  Frame frame;
  // Collision statistics (outputs.collision_spectrum): the contact points touching at the last step, sorted,
  // and the velocities at the start of the step (the approach speeds of this step's new contacts).
  bool collect = false;
  std::vector<TouchKey> touching_prev, touching_now;
  std::vector<Eigen::Vector3d> v_before, w_before;  // m/s, rad/s
  // The particle fields (outputs.particle_forces; docs/particle_fields.md): each particle's sum of contact
  // forces and of -l.F (3 V x its mean stress), from the manifolds' impulses. N, N m
  bool fields = false;
  std::vector<Eigen::Vector3d> contact_force_sum;
  std::vector<double> lever_fn;

  Impl(const Scene& s, const Charge& c);
  ~Impl();
  /// This engine's values of the library's globals and the restitution correction's settings, then applied.
  void set_library_settings();
  /// The pair cache and the broadphase of engine.bullet.broadphase, sized for the charge c.
  void make_broadphase(const Charge& c);
  /// The world over the dispatcher and broadphase: gravity, no CCD, and the drum's exact velocity.
  void make_world();
  /// The solver's settings from engine.bullet (the iteration count for the charge c).
  void set_solver(const Charge& c);
  /// The pair coefficients of every pair of user indices (materials.pair).
  void fill_material_table();
  void build_drum(double phi0_rad);  // the drum's bodies at angle phi0 (the first frame's). rad
  void set_drum_velocity();
  void build_particles(const Charge& c);
  void sort_manifolds();
  void read_state();
  void read_contacts();
  /// Adds contact point pt of particles pa, pb (-1: the drum) to the particle fields: impulse J on A (N s), overlap (m).
  void add_fields(int pa, int pb, const Eigen::Vector3d& J_on_a, double normal_impulse_Ns, double overlap_m);
  /// The particle fields from the sums add_fields made.
  void finish_fields();
  /// The frame's totals, once for all observers (they summed the frame each, three times a step).
  void sum_totals() {
    frame.totals_valid = false;
    frame.totals = frame_totals(frame, scene.run.gravity_m_s2);
    frame.totals_valid = true;
  }
  /// The frame's impact record for a touching contact point (pa, pb: particles or -1) if it is new.
  void note_touch(const btPersistentManifold& man, const btManifoldPoint& pt, int pa, int pb);
  int particle_of(const btCollisionObject* o) const { return o->getUserIndex() < kShellIndex ? o->getUserIndex2() : -1; }
  /// The pair type of a contact between a and b (pa, pb: their particles or -1 for a drum body).
  PairType pair_type_of(const btCollisionObject* a, const btCollisionObject* b, int pa, int pb) const {
    const auto& species = frame.props->species;
    if (pa >= 0 && pb >= 0) return particle_pair(species[size_t(pa)], species[size_t(pb)]);
    const btCollisionObject* wall = pa >= 0 ? b : a;
    return wall_pair(species[size_t(pa >= 0 ? pa : pb)], wall->getUserIndex() == kEndIndex ? WallKind::EndWall : WallKind::Shell);
  }
};

double BulletEngine::auto_dt(const Scene& s, const Charge& c) {
  double r_ball = std::numeric_limits<double>::infinity(), r_coal = r_ball;
  for (const auto& p : c.particles) {
    double& r = p.species == Species::Coal ? r_coal : r_ball;
    r = std::min(r, p.radius_m);
  }
  return bullet_automatic_dt_s(s, r_ball, r_coal);
}

double BulletEngine::checked_dt(const Scene& s, const Charge& c, std::string* rule) {
  if (s.engine.dt_s > 0) {
    if (rule) *rule = "scene engine.dt_s";
    return s.engine.dt_s;
  }
  if (rule) *rule = std::string("auto: ") + kBulletAutomaticDtRule;
  return BulletEngine::auto_dt(s, c);
}

BulletEngine::Impl::Impl(const Scene& s, const Charge& c) : scene(s), geo(make_drum_geometry(s)) {
  dt = BulletEngine::checked_dt(s, c, &dt_rule);
  set_library_settings();
  dispatcher = std::make_unique<SlabDispatcher>(&config);
  make_broadphase(c);
  make_world();
  set_solver(c);
  fill_material_table();

  build_drum(c.start_drum_angle_rad());
  build_particles(c);

  frame.props = make_props(c);
  start_frame_clock(frame, s, c);
  frame.dt_s = dt;
  collect = s.outputs.collision_spectrum;
  // Nothing has touched before the first step (the frame of t = start counts no contacts).
  frame.contacts.assign(c.particles.size(), 0);
  frame.ball_wall_contacts.assign(c.particles.size(), 0);
  fields = s.outputs.particle_forces;
  if (fields)
    for (auto* a : {&frame.contact_force_N, &frame.normal_force_N, &frame.pressure_Pa}) a->assign(c.particles.size(), 0.0);
  frame.collisions.recorded = collect;
  frame.collisions.dissipation_split = false;  // the solver's impulses are not split into dissipation per contact
  read_state();
  sum_totals();
}

void BulletEngine::Impl::set_library_settings() {
  const auto& bs = scene.engine.bullet;
  // Speed settings (docs/bullet.md, "What Debian's Bullet 3.24 does out of the box"): the defaults (breaking
  // threshold 0.02 m, DBVT margin 0.05 m) make dozens of pairs per 25 mm ball; small values cut a step
  // several times over (the figures are there). Bullet keeps them, and its callbacks, in globals of the
  // library; this engine holds its values and sets them whenever it builds or steps (use_library_globals).
  library.contact_breaking_threshold = btScalar(bs.contact_breaking_threshold_m);
  library.dbvt_margin = btScalar(bs.dbvt_margin_m);
  materials.impact_speed_m_s = bs.restitution_velocity_threshold_m_s;
  materials.erp_per_dt = bs.erp / dt;
  materials.split_threshold_m = btScalar(bs.split_penetration_threshold_m);
  materials.linear_slop_m = btScalar(bs.linear_slop_m);
  use_library_globals();
}

void BulletEngine::Impl::make_broadphase(const Charge& c) {
  const Scene& s = scene;
  const auto& bs = s.engine.bullet;
  // The uniform grid by default (GridBroadphase): sweep-and-prune's cost per body grows with the body count
  // on a long slice (its y and z axes get denser), the grid's does not; in paired runs it was faster at
  // every size measured (docs/bullet.md, "The uniform-grid broadphase"). Sweep-and-prune beat DBVT on the
  // coal slice (docs/bullet.md, "Every setting at a glance").
  pair_cache = std::make_unique<SortablePairCache>();
  const double ext = s.mill.radius_m + s.mill.stave_thickness_m + s.run.slice_length_m + 1.0;
  if (bs.broadphase == Broadphase::Sap)
    // Handles for every body: the particles, the shell segments and the two end walls (a shell of more
    // than ~60 segments overflowed a particles + 64 capacity and crashed).
    // No ray-cast accelerator: millsim casts no rays, and its per-body DBVT proxies are freed only body by
    // body (the destructor's shortcut below leaked them).
    broadphase = std::make_unique<bt32BitAxisSweep3>(btVector3(-ext, -ext, -ext), btVector3(ext, ext, ext),
                                                     unsigned(c.particles.size() + s.engine.bullet.shell_segments + 2 + 16), pair_cache.get(),
                                                     /*disableRaycastAccelerator=*/true);
  else if (bs.broadphase == Broadphase::Grid) {
    // Cells as large as the largest particle's AABB (its diameter plus the contact breaking threshold on
    // each side, as btCollisionWorld::updateSingleAabb pads it); the drum's bodies are larger and scan the
    // cells their boxes reach.
    double r_max = 0;
    for (const auto& p : c.particles) r_max = std::max(r_max, p.radius_m);
    broadphase = std::make_unique<GridBroadphase>(1.001 * 2 * (r_max + bs.contact_breaking_threshold_m) + 1e-6, pair_cache.get());
  } else
    broadphase = std::make_unique<btDbvtBroadphase>(pair_cache.get());
}

void BulletEngine::Impl::make_world() {
  const auto& bs = scene.engine.bullet;
  const int threads = bullet_threads(bs, omp_get_max_threads());
  solver = std::make_unique<DomainSolver>(bs.solver_domains, threads);
  tuner = TeamTuner(threads, bs.thread_policy == ThreadPolicy::Adaptive);
  world = std::make_unique<OneIslandWorld>(dispatcher.get(), broadphase.get(), solver.get(), &config);
  world->setGravity(btVector3(0, 0, btScalar(-scene.run.gravity_m_s2)));
  world->getDispatchInfo().m_useContinuous = false;  // CCD covers neither compounds nor two fast bodies
  // Bullet derives a kinematic body's velocity from its change of pose in saveKinematicState(), through
  // acos of the rotation quaternion's w = cos(omega dt / 2). In single precision w rounds to 1 once
  // omega dt < ~7e-4 rad: the paper drum (omega = 1.84 rad/s) then moves at 0 m/s in every contact below
  // ~1/2600 s, and at coarser steps its speed scatters step by step (docs/bullet.md, "The step-dependence
  // that was: the drum's velocity"). The pre-tick callback runs after saveKinematicState() and before the
  // contacts are solved: it sets the drum's exact angular velocity, so friction and restitution see the
  // shell speed at any step.
  if (scene.engine.bullet.drum_velocity == DrumVelocity::Exact)
    world->setInternalTickCallback([](btDynamicsWorld* w, btScalar) { static_cast<Impl*>(w->getWorldUserInfo())->set_drum_velocity(); }, this,
                                   /*isPreTick=*/true);
}

void BulletEngine::Impl::set_solver(const Charge& c) {
  const auto& bs = scene.engine.bullet;
  auto& si = world->getSolverInfo();
  iterations = bullet_solver_iterations(bs, c.report.coal > 0);
  si.m_numIterations = iterations;
  si.m_splitImpulse = 1;
  // Penetrations deeper than this are corrected by split impulse (no energy added); shallower ones by
  // Baumgarte (erp), which adds energy. -1...-2 mm keeps restitution right while a resting bed stays still.
  si.m_splitImpulsePenetrationThreshold = btScalar(bs.split_penetration_threshold_m);
  // Bullet zeroes restitution below this approach speed (default 0.2 m/s); 0 keeps the set e at any speed.
  si.m_restitutionVelocityThreshold = btScalar(bs.restitution_velocity_threshold_m_s);
  // Contacts correct a fraction m_erp2 of their penetration per step: by Baumgarte (in the velocity, which
  // feeds energy into the bounce) above the split threshold, by split impulse (positions only) below it.
  si.m_erp2 = btScalar(bs.erp);
  si.m_splitImpulseTurnErp = btScalar(bs.split_turn_erp);
  si.m_linearSlop = btScalar(bs.linear_slop_m);
  // Bullet applies restitution only to contacts younger than 2 steps; a sphere-box contact is found
  // while still within the breaking threshold and then ages before the impact, which ate the bounce.
  si.m_restingContactRestitutionThreshold = std::numeric_limits<int>::max();
  // Two friction directions give static friction in the whole tangent plane (one direction, Bullet's
  // default, follows the slip velocity and leaves the other free).
  if (bs.friction_directions == 2) si.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  // The charge is one island anyway; not splitting saves the island bookkeeping.
  world->getSimulationIslandManager()->setSplitIslands(false);
}

void BulletEngine::Impl::fill_material_table() {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const bool pi = i < kShellIndex, pj = j < kShellIndex;
      PairCoefficients pc{};
      if (pi && pj)
        pc = scene.contact[particle_pair(Species(i), Species(j))];
      else if (pi || pj) {
        const Species sp = Species(pi ? i : j);
        const int w = pi ? j : i;
        pc = scene.contact[wall_pair(sp, w == kShellIndex ? WallKind::Shell : WallKind::EndWall)];
      }
      materials.pair[i][j] = pc;
    }
}

BulletEngine::Impl::~Impl() {
  // Removing bodies one by one (or letting ~btCollisionWorld do it) cleans the pair cache per body,
  // O(bodies x pairs): minutes for 47 000 bodies. The broadphase, dispatcher and configuration own all
  // proxies, pairs, manifolds and algorithms and free them wholesale, so detach the bodies first.
  // Their pairs' collision algorithms (and the manifolds those own) are freed first, pair by pair: the
  // pair cache's destructor frees only its arrays, which left them leaking (LeakSanitizer).
  struct FreeAlgorithms final : btOverlapCallback {
    btOverlappingPairCache* cache = nullptr;
    btDispatcher* dispatcher = nullptr;
    bool processOverlap(btBroadphasePair& pair) override {
      cache->cleanOverlappingPair(pair, dispatcher);
      return false;  // keep the pair; only its algorithm goes
    }
  } free_algorithms;
  free_algorithms.cache = broadphase->getOverlappingPairCache();
  free_algorithms.dispatcher = dispatcher.get();
  free_algorithms.cache->processAllOverlappingPairs(&free_algorithms, dispatcher.get());
  for (int i = world->getNumCollisionObjects() - 1; i >= 0; --i) world->getCollisionObjectArray()[i]->setBroadphaseHandle(nullptr);
  world.reset();
}

void BulletEngine::Impl::build_drum(double phi0) {
  // The shell is split into angular segments (separate kinematic bodies: shorter steps, docs/bullet.md,
  // "What Debian's Bullet 3.24 does out of the box"), each
  // a btCompoundShape of its staves and lifters; body origins lie on the axis, so a body's velocity is
  // exactly the drum's angular velocity.
  const int nseg = std::max(1, std::min<int>(scene.engine.bullet.shell_segments, int(geo.staves.size())));
  std::vector<btCompoundShape*> compounds;
  for (int k = 0; k < nseg; ++k) {
    auto cs = std::make_unique<btCompoundShape>(true, 0);
    compounds.push_back(cs.get());
    shapes.push_back(std::move(cs));
  }
  auto add_box = [&](const DrumBox& b) {
    const double a = std::fmod(b.angle_rad, 2 * std::numbers::pi);
    const int seg = std::clamp(int(std::floor(a / (2 * std::numbers::pi) * nseg + 1e-9)), 0, nseg - 1);
    auto shape = std::make_unique<btBoxShape>(btVector3(btScalar(b.half_axial_m), btScalar(b.half_tangential_m), btScalar(b.half_radial_m)));
    shape->setMargin(0);  // boxes are exact: no rounded margin
    const Eigen::Matrix3d m = DrumGeometry::box_rotation(b, 0.0);
    btMatrix3x3 basis(btScalar(m(0, 0)), btScalar(m(0, 1)), btScalar(m(0, 2)), btScalar(m(1, 0)), btScalar(m(1, 1)), btScalar(m(1, 2)),
                      btScalar(m(2, 0)), btScalar(m(2, 1)), btScalar(m(2, 2)));
    btTransform local(basis, to_bt(DrumGeometry::box_center(b, 0.0)));
    compounds[seg]->addChildShape(local, shape.get());
    shapes.push_back(std::move(shape));
  };
  for (const auto& b : geo.staves) add_box(b);
  for (const auto& b : geo.lifters) add_box(b);

  auto add_kinematic = [&](btCollisionShape* shape, int user_index, const btTransform& offset) {
    btRigidBody::btRigidBodyConstructionInfo ci(0, nullptr, shape);
    auto body = std::make_unique<btRigidBody>(ci);
    body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    body->setActivationState(DISABLE_DEACTIVATION);
    body->setUserIndex(user_index);
    body->setUserPointer(&materials);
    body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
    body->setMotionState(nullptr);
    (void)offset;
    world->addRigidBody(body.get());
    drum.push_back(std::move(body));
  };
  for (auto* cs : compounds)
    if (cs->getNumChildShapes() > 0) add_kinematic(cs, kShellIndex, btTransform::getIdentity());  // an empty compound has no AABB
  if (geo.mesh) {
    // A mesh liner: its segments are bodies of their own, each a triangle-mesh shape (bullet_liner_mesh.h).
    mesh_parts = make_bullet_mesh_parts(*geo.mesh, std::max(1, scene.engine.bullet.shell_segments));
    for (size_t k = 0; k < mesh_parts.size(); ++k) {
      add_kinematic(mesh_parts[k].shape.get(), kShellIndex, btTransform::getIdentity());
      drum.back()->setUserIndex3(int(k));
    }
  }

  // End walls: boxes covering the disc at x = +-l/2 (separate kinematic bodies, not children of the
  // shell compounds). They turn with the drum; frictionless unless the scene says otherwise.
  const double t = 0.05, half = geo.radius_m + geo.stave_thickness_m + 0.1;
  for (int side : {-1, 1}) {
    auto shape = std::make_unique<btBoxShape>(btVector3(btScalar(t), btScalar(half), btScalar(half)));
    shape->setMargin(0);
    auto cs = std::make_unique<btCompoundShape>(false, 1);
    cs->addChildShape(btTransform(btQuaternion::getIdentity(), btVector3(btScalar(side * (geo.half_length_m + t)), 0, 0)), shape.get());
    shapes.push_back(std::move(shape));
    btCompoundShape* raw = cs.get();
    shapes.push_back(std::move(cs));
    add_kinematic(raw, kEndIndex, btTransform::getIdentity());
  }

  // Pose and interpolation pose initialised once before the first step (a jump explodes the charge);
  // afterwards the pose comes from the motion state only (setting the interpolation pose every step
  // would zero the velocity Bullet derives, and the shell would turn under the charge without carrying it).
  drum_state.phi = phi0;
  for (auto& b : drum) {
    b->setWorldTransform(drum_transform(phi0));
    b->setInterpolationWorldTransform(drum_transform(phi0));
    b->setMotionState(&drum_state);
  }
}

void BulletEngine::Impl::set_drum_velocity() {
  const btVector3 w(btScalar(-drum_state.omega), 0, 0);
  for (auto& b : drum) {
    b->setLinearVelocity(btVector3(0, 0, 0));  // body origins lie on the axis
    b->setAngularVelocity(w);
  }
}

void BulletEngine::Impl::build_particles(const Charge& c) {
  // Bodies are created in the order of their axial position x, not in the charge's (bottom-up) order.
  // Creation order is memory order and every index Bullet keeps (broadphase uid, world and solver-body
  // index); a sphere's contacts lie within 2 r_max in x, and the charge mixes fast across the section but
  // slowly along the axis, so x order keeps the bodies of a contact close in memory during a whole run.
  // In the bottom-up order the turning charge soon made every body access a cache miss.
  world_order.resize(c.particles.size());
  for (size_t i = 0; i < world_order.size(); ++i) world_order[i] = int(i);
  std::stable_sort(world_order.begin(), world_order.end(),
                   [&](int a, int b) { return c.particles[a].position_m.x() < c.particles[b].position_m.x(); });
  particles.resize(c.particles.size());
  btSphereShape* coal_shape = nullptr;
  for (const int i : world_order) {
    const Particle& p = c.particles[i];
    btSphereShape* shape = nullptr;
    if (p.species == Species::Coal && coal_shape && coal_shape->getRadius() == btScalar(p.radius_m)) {
      shape = coal_shape;
    } else {
      auto sp = std::make_unique<btSphereShape>(btScalar(p.radius_m));
      shape = sp.get();
      shapes.push_back(std::move(sp));
      if (p.species == Species::Coal) coal_shape = shape;
    }
    btVector3 inertia;
    shape->calculateLocalInertia(btScalar(p.mass_kg), inertia);  // 2/5 m r^2
    if (p.inertia_kg_m2 > 0) inertia.setValue(btScalar(p.inertia_kg_m2), btScalar(p.inertia_kg_m2), btScalar(p.inertia_kg_m2));
    btRigidBody::btRigidBodyConstructionInfo ci(btScalar(p.mass_kg), nullptr, shape, inertia);
    ci.m_linearDamping = 0;  // setDamping is air drag on absolute velocity: it would brake balls riding the shell
    ci.m_angularDamping = 0;
    ci.m_startWorldTransform = btTransform(btQuaternion::getIdentity(), to_bt(p.position_m));
    auto body = std::make_unique<btRigidBody>(ci);
    body->setActivationState(DISABLE_DEACTIVATION);  // sleeping off
    // The implicit gyroscopic term costs time and does nothing for a sphere.
    body->setFlags(body->getFlags() & ~BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
    body->setUserIndex(static_cast<int>(p.species));
    body->setUserIndex2(static_cast<int>(i));
    body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
    body->setUserPointer(&materials);
    body->setLinearVelocity(to_bt(p.velocity_m_s));
    body->setAngularVelocity(to_bt(p.omega_rad_s));
    world->addRigidBody(body.get());
    particles[i] = std::move(body);
  }
}

void BulletEngine::Impl::sort_manifolds() {
  // The solver takes the contacts in the dispatcher's manifold order, which is the order the contacts
  // began in: random in space, so each contact's two bodies were a cache miss once the bodies outgrew
  // the cache. Sorted by their bodies' world index (x order, build_particles), the solver walks the
  // charge along the axis.
  const int nm = dispatcher->getNumManifolds();
  btPersistentManifold** m = dispatcher->getInternalManifoldPointer();
  manifold_keys.resize(size_t(nm));
  const std::uint64_t nd = drum.size();
  for (int k = 0; k < nm; ++k) {
    std::uint64_t a = std::uint64_t(m[k]->getBody0()->getWorldArrayIndex()), b = std::uint64_t(m[k]->getBody1()->getWorldArrayIndex());
    if (a < nd || (b >= nd && b < a)) std::swap(a, b);  // a: the particle, or the lower-indexed one of two particles
    manifold_keys[size_t(k)] = {(a << 32) | b, m[k]};
  }
  std::stable_sort(manifold_keys.begin(), manifold_keys.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  for (int k = 0; k < nm; ++k) {
    m[k] = manifold_keys[size_t(k)].second;
    m[k]->m_index1a = k;  // the dispatcher's own back-index, used when it releases a manifold
  }
}

void BulletEngine::Impl::read_state() {
  const size_t n = particles.size();
  frame.position_m.resize(n);
  frame.velocity_m_s.resize(n);
  frame.omega_rad_s.resize(n);
  for (const int i : world_order) {
    const btRigidBody* b = particles[i].get();
    frame.position_m[i] = to_eigen(b->getWorldTransform().getOrigin());
    frame.velocity_m_s[i] = to_eigen(b->getLinearVelocity());
    frame.omega_rad_s[i] = to_eigen(b->getAngularVelocity());
  }
}

void BulletEngine::Impl::read_contacts() {
  const size_t n = particles.size();
  frame.contacts.assign(n, 0);
  frame.ball_wall_contacts.assign(n, 0);
  frame.wall_contacts.clear();
  frame.max_overlap_m = 0;
  frame.max_overlap_rel = 0;
  frame.max_overlap_particle = -1;
  frame.overlaps.clear();
  if (collect) {
    frame.collisions.impacts.clear();
    touching_now.clear();
  }
  if (fields) {
    contact_force_sum.assign(n, Eigen::Vector3d::Zero());
    lever_fn.assign(n, 0.0);
    frame.normal_force_N.assign(n, 0.0);
  }
  double torque_impulse = 0;  // x component of sum r x J on the drum. N m s
  const auto& radius = frame.props->radius_m;
  const auto& species = frame.props->species;
  const int nm = dispatcher->getNumManifolds();
  for (int m = 0; m < nm; ++m) {
    const btPersistentManifold* man = dispatcher->getManifoldByIndexInternal(m);
    const int np = man->getNumContacts();
    if (np == 0) continue;
    const btCollisionObject* a = man->getBody0();
    const btCollisionObject* b = man->getBody1();
    const int pa = particle_of(a), pb = particle_of(b);
    for (int k = 0; k < np; ++k) {
      const btManifoldPoint& pt = man->getContactPoint(k);
      const double dist = double(pt.getDistance());
      const bool touching = dist <= 0 || pt.getAppliedImpulse() > 0;
      if (!touching) continue;
      if (collect) note_touch(*man, pt, pa, pb);
      if (pa >= 0) ++frame.contacts[pa];
      if (pb >= 0) ++frame.contacts[pb];
      if (pa >= 0 && (pb < 0 || species[pb] == Species::Ball)) ++frame.ball_wall_contacts[pa];
      if (pb >= 0 && (pa < 0 || species[pa] == Species::Ball)) ++frame.ball_wall_contacts[pb];
      const double overlap = -dist;
      const double rmin = (pa >= 0 && pb >= 0) ? std::min(radius[pa], radius[pb]) : radius[pa >= 0 ? pa : pb];
      if (overlap > 0) {
        if (overlap / rmin > frame.max_overlap_rel) {
          frame.max_overlap_rel = overlap / rmin;
          frame.max_overlap_m = overlap;
          frame.max_overlap_particle = pa >= 0 ? pa : pb;
        }
        frame.overlaps.add(pair_type_of(a, b, pa, pb), overlap / rmin);
      }
      // Bullet applies +J along normalWorldOnB (B towards A) to body A and -J to B, and the friction impulses
      // along the lateral directions likewise.
      const Eigen::Vector3d nB = to_eigen(pt.m_normalWorldOnB);
      const Eigen::Vector3d jn = nB * double(pt.getAppliedImpulse());
      const Eigen::Vector3d jt = to_eigen(pt.m_lateralFrictionDir1) * double(pt.m_appliedImpulseLateral1) +
                                 to_eigen(pt.m_lateralFrictionDir2) * double(pt.m_appliedImpulseLateral2);
      if (fields) add_fields(pa, pb, jn + jt, double(pt.getAppliedImpulse()), std::max(0.0, overlap));
      if (pa >= 0 && pb >= 0) continue;
      // A particle-drum contact.
      const bool particle_is_a = pa >= 0;
      const double sign = particle_is_a ? 1.0 : -1.0;  // impulse on the particle = sign * (jn + jt)
      const Eigen::Vector3d wall_point = to_eigen(particle_is_a ? pt.getPositionWorldOnB() : pt.getPositionWorldOnA());
      const Eigen::Vector3d on_drum = -sign * (jn + jt);
      torque_impulse += wall_point.y() * on_drum.z() - wall_point.z() * on_drum.y();
      WallContact wc;
      wc.particle = particle_is_a ? pa : pb;
      wc.wall = (particle_is_a ? b : a)->getUserIndex() == kEndIndex ? WallKind::EndWall : WallKind::Shell;
      wc.point_m = wall_point;
      wc.normal = sign * nB;
      wc.normal_impulse_Ns = double(pt.getAppliedImpulse());
      wc.tangential_impulse_Ns = sign * jt;
      wc.overlap_m = std::max(0.0, overlap);
      frame.wall_contacts.push_back(wc);
    }
  }
  frame.drum_torque_Nm = torque_impulse / dt;
  if (fields) finish_fields();
  if (collect) {
    // Impacts in particle order (the manifolds' order changes as they are sorted and released).
    std::stable_sort(frame.collisions.impacts.begin(), frame.collisions.impacts.end(),
                     [](const Impact& x, const Impact& y) { return std::tie(x.particle, x.other) < std::tie(y.particle, y.other); });
    std::sort(touching_now.begin(), touching_now.end());
    touching_now.erase(std::unique(touching_now.begin(), touching_now.end()), touching_now.end());
    touching_prev.swap(touching_now);
  }
}

void BulletEngine::Impl::add_fields(int pa, int pb, const Eigen::Vector3d& J_on_a, double normal_impulse_Ns, double overlap_m) {
  // The lever of a sphere to its contact point lies along the normal: r - overlap/2 for two particles (the
  // point in the middle of the overlap, as in the DEM), r - overlap against the drum (the point on the wall). Only
  // the normal impulse has a moment about the centre, so -l.F = lever x the normal force on either side.
  const auto& radius = frame.props->radius_m;
  const double half = pa >= 0 && pb >= 0 ? 0.5 : 1.0;
  const double normal_N = std::abs(normal_impulse_Ns) / dt;
  for (const int p : {pa, pb}) {
    if (p < 0) continue;
    contact_force_sum[size_t(p)] += (p == pa ? 1.0 : -1.0) * J_on_a / dt;
    frame.normal_force_N[size_t(p)] += normal_N;
    lever_fn[size_t(p)] += (radius[size_t(p)] - half * overlap_m) * normal_impulse_Ns / dt;
  }
}

void BulletEngine::Impl::finish_fields() {
  const auto& radius = frame.props->radius_m;
  const size_t n = radius.size();
  frame.contact_force_N.resize(n);
  frame.pressure_Pa.resize(n);
  for (size_t i = 0; i < n; ++i) {
    frame.contact_force_N[i] = contact_force_sum[i].norm();
    frame.pressure_Pa[i] = mean_stress_Pa(lever_fn[i], radius[i]);
  }
}

void BulletEngine::Impl::note_touch(const btPersistentManifold& man, const btManifoldPoint& pt, int pa, int pb) {
  const btCollisionObject* a = man.getBody0();
  const btCollisionObject* b = man.getBody1();
  // A mesh part's contacts name a triangle; the wall is its facet (a ball crossing a face's seam is no new touch).
  const auto part = [&](const btCollisionObject* o, int index) {
    const int seg = o->getUserIndex3();
    return seg >= 0 && index >= 0 && size_t(index) < mesh_parts[size_t(seg)].facet_of.size() ? mesh_parts[size_t(seg)].facet_of[size_t(index)] : index;
  };
  TouchKey key{a->getWorldArrayIndex(), b->getWorldArrayIndex(), part(a, pt.m_index0), part(b, pt.m_index1)};
  if (key.a > key.b) key = TouchKey{key.b, key.a, key.part_b, key.part_a};
  touching_now.push_back(key);
  if (std::binary_search(touching_prev.begin(), touching_prev.end(), key)) return;
  // A new touching point: its approach from the velocities before the step. normalWorldOnB points from B to
  // A; a drum point moves with omega x p, omega = (-w, 0, 0).
  const double w = frame.drum_speed_rad_s;
  const auto point_velocity = [&](int p, const btVector3& at) -> Eigen::Vector3d {
    const Eigen::Vector3d x = to_eigen(at);
    if (p < 0) return {0, w * x.z(), -w * x.y()};
    return v_before[size_t(p)] + w_before[size_t(p)].cross(x - frame.position_m[size_t(p)]);
  };
  const Eigen::Vector3d n = to_eigen(pt.m_normalWorldOnB);
  const Eigen::Vector3d rel = point_velocity(pa, pt.getPositionWorldOnA()) - point_velocity(pb, pt.getPositionWorldOnB());
  const double vn = -rel.dot(n);
  if (!(vn > 0)) return;
  const auto& props = *frame.props;
  Impact im;
  const int p = pa >= 0 ? pa : pb, q = pa >= 0 ? pb : -1;
  im.type = pair_type_of(a, b, pa, pb);
  im.reduced_mass_kg = q >= 0 ? props.mass_kg[size_t(p)] * props.mass_kg[size_t(q)] / (props.mass_kg[size_t(p)] + props.mass_kg[size_t(q)])
                              : props.mass_kg[size_t(p)];
  im.particle = std::min(p, q >= 0 ? q : p);
  im.other = q >= 0 ? std::max(p, q) : -1;
  im.normal_speed_m_s = vn;
  im.tangential_speed_m_s = (rel + vn * n).norm();
  frame.collisions.impacts.push_back(im);
}

BulletEngine::BulletEngine(const Scene& s, const Charge& c) : impl_(std::make_unique<Impl>(s, c)) {}
BulletEngine::~BulletEngine() = default;

void BulletEngine::step() {
  Impl& m = *impl_;
  m.use_library_globals();
  const double t0 = m.frame.time_s;
  // The drum turns during a step that ends after t = 0 (the first rotating step starts at t = 0).
  const double w = advance_drum(m.frame, m.scene, m.dt);
  m.drum_state.phi = m.frame.drum_angle_rad;
  m.drum_state.omega = w;
  // Both orders decay slowly (new pairs and contacts are appended, released ones refilled from the end);
  // sorting every few steps keeps them close to x order at a fraction of a per-step sort's cost. The
  // sphere pairs' algorithms and manifolds then move into the pairs' order in memory (relaying them out
  // less often made the run slower: docs/bullet.md, "The contact slab", has the cost and the timings).
  const bool sorts = m.frame.step % kSortEvery == 0;
  if (sorts) {
    m.pair_cache->sort_pairs();
    m.dispatcher->relayout(m.pair_cache->getOverlappingPairArray());
    m.sort_manifolds();
  }
  if (m.collect) {
    m.v_before = m.frame.velocity_m_s;
    m.w_before = m.frame.omega_rad_s;
  }
  // One internal step of exactly dt per call (maxSubSteps = 0: no interpolation, no accumulator).
  // The solver's team is the tuner's (the state does not depend on it); a sorting step is not compared.
  m.solver->set_team(m.tuner.team());
  m.tuner.start_step();
  m.world->stepSimulation(btScalar(m.dt), 0, btScalar(m.dt));
  m.tuner.end_step(sorts);
  m.frame.step += 1;
  m.frame.time_s = t0 + m.dt;
  m.read_state();
  m.read_contacts();
  m.sum_totals();
}

namespace {
/// A body's pose and velocities as a checkpoint stores them (double whatever btScalar is).
struct BodyRecord {
  double origin[3], rotation[4], velocity[3], omega[3];  // m; quaternion x y z w; m/s; rad/s
};
}  // namespace

void BulletEngine::save_state(StateWriter& w) const {
  const Impl& m = *impl_;
  w.put("bullet.particles", std::uint64_t(m.particles.size()));
  save_frame(w, m.frame);
  std::vector<BodyRecord> bodies(m.particles.size());
  for (size_t i = 0; i < bodies.size(); ++i) {
    const btRigidBody& b = *m.particles[i];
    const btVector3 o = b.getWorldTransform().getOrigin(), v = b.getLinearVelocity(), a = b.getAngularVelocity();
    const btQuaternion q = b.getWorldTransform().getRotation();
    bodies[i] = BodyRecord{{o.x(), o.y(), o.z()}, {q.x(), q.y(), q.z(), q.w()}, {v.x(), v.y(), v.z()}, {a.x(), a.y(), a.z()}};
  }
  w.put("bullet.bodies", bodies);
  w.put("bullet.drum_phi_rad", m.drum_state.phi);
  w.put("bullet.drum_omega_rad_s", m.drum_state.omega);
  // The contacts touching now, from which the next step's impacts are told (the scene is the same on resume).
  if (m.collect) w.put("bullet.touching_points", m.touching_prev);
}

void BulletEngine::restore_state(StateReader& r) {
  Impl& m = *impl_;
  const auto n = static_cast<long long>(m.particles.size());
  if (r.value<std::uint64_t>("bullet.particles") != std::uint64_t(n)) r.fail("bullet.particles", "another particle count than this scene's charge");
  restore_frame(r, m.frame);
  m.sum_totals();
  if (std::abs(m.frame.dt_s - m.dt) > 1e-15 * m.dt) r.fail("frame.dt_s", "written with another time step than this scene gives");
  std::vector<BodyRecord> bodies;
  r.get("bullet.bodies", bodies, n);
  r.get("bullet.drum_phi_rad", m.drum_state.phi);
  r.get("bullet.drum_omega_rad_s", m.drum_state.omega);
  if (m.collect) r.get("bullet.touching_points", m.touching_prev);
  for (size_t i = 0; i < bodies.size(); ++i) {
    const BodyRecord& s = bodies[i];
    const btTransform t(btQuaternion(btScalar(s.rotation[0]), btScalar(s.rotation[1]), btScalar(s.rotation[2]), btScalar(s.rotation[3])),
                        btVector3(btScalar(s.origin[0]), btScalar(s.origin[1]), btScalar(s.origin[2])));
    btRigidBody& b = *m.particles[i];
    b.setWorldTransform(t);
    b.setInterpolationWorldTransform(t);
    b.setLinearVelocity(btVector3(btScalar(s.velocity[0]), btScalar(s.velocity[1]), btScalar(s.velocity[2])));
    b.setAngularVelocity(btVector3(btScalar(s.omega[0]), btScalar(s.omega[1]), btScalar(s.omega[2])));
    b.setInterpolationLinearVelocity(b.getLinearVelocity());
    b.setInterpolationAngularVelocity(b.getAngularVelocity());
    b.clearForces();
  }
  // The drum where the saved step left it: the next saveKinematicState() measures its turn from here.
  const btTransform drum_t = drum_transform(m.drum_state.phi);
  for (auto& b : m.drum) {
    b->setWorldTransform(drum_t);
    b->setInterpolationWorldTransform(drum_t);
  }
  if (m.scene.engine.bullet.drum_velocity == DrumVelocity::Exact) m.set_drum_velocity();
  m.use_library_globals();
  m.world->updateAabbs();
}

std::string BulletEngine::restore_caveat() const {
  return "bullet: contact manifolds (warm-start impulses) and the broadphase pair cache are not carried; the first step after the restore "
         "finds the contacts anew and solves them cold";
}

const Frame& BulletEngine::frame() const { return impl_->frame; }

EngineInfo BulletEngine::info() const {
  EngineInfo i;
  i.name = "bullet";
  i.precision = sizeof(btScalar) == 8 ? "float64" : "float32";
  i.threads = bullet_threads(impl_->scene.engine.bullet, omp_get_max_threads());
  i.dt_s = impl_->dt;
  i.dt_rule = impl_->dt_rule;
  const auto& bs = impl_->scene.engine.bullet;
  std::ostringstream o;
  o << "iterations=" << impl_->iterations << " coal_step_fraction=" << bs.coal_step_fraction << " split_threshold_m=" << bs.split_penetration_threshold_m
    << " restitution_threshold_m_s=" << bs.restitution_velocity_threshold_m_s << " breaking_threshold_m=" << bs.contact_breaking_threshold_m
    << " dbvt_margin_m=" << bs.dbvt_margin_m << " erp=" << bs.erp << " segments=" << bs.shell_segments
    << " friction_directions=" << bs.friction_directions << " drum_velocity=" << enum_name(bs.drum_velocity) << " solver_domains=" << bs.solver_domains
    << " thread_policy=" << enum_name(bs.thread_policy);
  i.settings = o.str();
  return i;
}

}  // namespace millsim
