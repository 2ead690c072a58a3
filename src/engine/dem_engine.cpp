// Eigen vectorises a Vector3d as one packet of 2 and a scalar; here that costs more than it saves (the
// contact kernel ran ~20 % faster as plain scalar code, measured on this machine).
#define EIGEN_UNALIGNED_VECTORIZE 0
#include "engine/dem_engine.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/dem_walls.h"
#include "engine/drum_geometry.h"
#include "engine/neighbor_list.h"
#include "engine/team_tuner.h"
#include "util/error.h"

namespace millsim {
namespace {

std::string num(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

using Vec = Eigen::Vector3d;
constexpr std::uint8_t kBall = static_cast<std::uint8_t>(Species::Ball);

/// What a listed pair carries from step to step.
struct PairSlot {
  Vec spring;      ///< tangential spring. m
  double damping;  ///< normal damping coefficient 2 gamma sqrt(m* k_n). N s/m
};
/// The dissipative parts of a touching pair's force, for the work pass (collision statistics only).
struct PairWork {
  Vec force;      ///< dissipative part of the force on the owner. N
  Vec torque;     ///< rolling-resistance torque on the owner. N m
  Vec n;          ///< contact normal, partner towards owner
  double li, lj;  ///< levers of the contact point from the two centres. m
};
/// The same for a touching wall contact.
struct WallWork {
  Vec force;          ///< dissipative part of the force on the particle. N
  Vec torque;         ///< rolling-resistance torque on the particle. N m
  Vec arm;            ///< contact point - particle centre. m
  Vec wall_velocity;  ///< velocity of the wall at the contact point. m/s
  std::uint8_t type;  ///< PairType
};
/// What the owner pass leaves for the partner of a touching pair.
struct PairOut {
  Vec force;                   ///< force on the partner is minus this. N
  Vec torque;                  ///< torque on the partner. N m
  std::uint8_t owner_is_ball;  ///< the owner is a ball (for the partner's ball_wall_contacts)
};

}  // namespace

struct DemEngine::Impl {
  struct RowCollect;
  /// An impact of particle i with j (-1: a wall) of reduced mass m (kg), from the kinematics of the contact's
  /// first evaluation: the half-step velocities are those the pair closed with. Approaching contacts only.
  static void record_impact(RowCollect& c, PairType type, int i, int j, const ContactKinematics& kin, double m_kg);
  const Scene& scene;
  ContactTable table;
  DrumGeometry geo;
  double dt = 0;
  std::string dt_rule;
  double skin = 0;
  int threads = 1;            // threads the engine is set to use
  TeamTuner tuner{1, false};  // threads the parallel loops run with this step: tuner.team() (1 for tiny charges)
  Frame frame;

  // Particles (index order of the charge). Position, velocity and spin live in the frame; during a step
  // the frame's velocities hold the half-step values.
  std::vector<double> radius, inv_radius, mass, inv_mass, inertia, inv_inertia;
  std::vector<std::uint8_t> species, shell_law, end_law;  // species; pair type of its shell and end-wall contacts
  std::vector<double> damp_shell, damp_end;               // normal damping of each particle's wall contacts. N s/m
  std::vector<Vec> force, torque;                         // from the last evaluation. N, N m
  std::vector<Vec> v_pred, w_pred;                        // predicted end-of-step velocities. m/s, rad/s
  std::vector<Vec> x_ref;                                 // positions at the last list build. m
  double phi_ref = 0;                                     // drum angle at the last list build. rad
  // Per-particle results of the owner pass.
  std::vector<Vec> own_force, own_torque;
  std::vector<std::uint16_t> own_contacts, own_ball_wall;
  std::vector<double> wall_torque_x, overlap_rel, overlap_m;

  // Pairs: list, and per entry the carried state, touching flag and the owner pass's output.
  NeighborList pairs;
  std::vector<PairSlot> slot;
  std::vector<std::uint8_t> touching;
  std::vector<PairOut> out;
  // Walls: list, and per entry the spring, flag and what the contact did.
  DemWalls walls;
  WallList wall_list;
  std::vector<Vec> wall_spring, wall_tangential;
  std::vector<std::uint8_t> wall_touching;
  std::vector<WallHit> wall_hit;
  std::vector<double> wall_normal;

  double drum_torque_prev = 0;  // x torque on the drum at the last evaluation. N m

  // Collision statistics (outputs.collision_spectrum): per-thread impact lists, merged in particle order,
  // and per-particle dissipation per pair type, summed in index order (no sum depends on the threads).
  bool collect = false;
  std::vector<std::vector<Impact>> thread_impacts;
  std::vector<std::array<double, kPairTypeCount>> own_dissipated;  // J
  std::vector<PairWork> pair_work;                                 // per pair entry
  std::vector<WallWork> wall_work;                                 // per wall entry

  Impl(const Scene& s, const Charge& c);
  void rebuild();
  /// Forces at the current positions, the partner pass's half kick (not when `initial`), the frame's
  /// contacts, drum torque, deepest overlap and wall contacts.
  void evaluate(bool initial);
  template <bool C>
  void evaluate_passes(bool initial);
  /// What one particle's own contacts (its row of pairs, its walls) add up to in the owner pass.
  struct RowSum {
    Vec force = Vec::Zero(), torque = Vec::Zero();  // on the particle. N, N m
    int contacts = 0, heavy = 0;                    // contacts; of them with balls and walls
    double overlap_rel = 0, overlap_m = 0;          // deepest overlap: of the smaller radius, 1; and m
    double drum_torque_x = 0;                       // x torque of its wall contacts on the drum. N m
  };
  /// What one particle's own contacts add to the collision statistics (C = true only).
  struct RowCollect {
    std::array<double, kPairTypeCount> dissipated{};  // J
    std::vector<Impact>* impacts = nullptr;           // the thread's list
  };
  /// The owner pass of particle i: its row of pairs (pair_row, results into the pair slots) and its walls
  /// (wall_row), summed into its own_* entries. The spring advances by spring_dt (s). C: also the
  /// collision statistics (impacts into the thread's list, dissipation into own_dissipated).
  template <bool C>
  void owner_pass(int i, double spring_dt);
  /// pair_row sums particle i's row of pairs from zero; wall_row adds its walls to the pairs' sums r. The
  /// sums travel by value (not as references into the engine) so that they can stay in registers.
  template <bool C>
  RowSum pair_row(int i, double spring_dt, RowCollect* c);
  template <bool C>
  RowSum wall_row(int i, double spring_dt, RowSum r, RowCollect* c);
  /// The work pass of particle i (collision statistics, after the last half kick): the dissipative forces of
  /// its own contacts against the end-of-step velocities, added to own_dissipated[i].
  void work_pass(int i);
  /// The step's impacts in particle order and its dissipation per pair type, into the frame.
  void gather_collisions();
  /// Sizes the work slots to the lists (collision statistics only).
  void size_work_slots();
  /// The partner pass of particle j: its own sums, the pairs it is partner in, gravity; then the half kick.
  void partner_pass(int j, bool initial);
  /// Drum torque (averaged over the step unless `initial`) and the deepest overlap, summed in index order.
  void drum_torque_and_deepest_overlap(bool initial);
  /// The frame's wall contacts (end-of-step forces times dt), in index order.
  void collect_wall_contacts();
  void kick_drift();
  double elastic_energy() const;
};

void DemEngine::Impl::record_impact(RowCollect& c, PairType type, int i, int j, const ContactKinematics& kin, double m) {
  const double vn = -kin.v_half.dot(kin.n);
  if (!(vn > 0)) return;
  Impact im;
  im.type = type;
  im.particle = i;
  im.other = j;
  im.normal_speed_m_s = vn;
  im.tangential_speed_m_s = (kin.v_half + vn * kin.n).norm();
  im.reduced_mass_kg = m;
  c.impacts->push_back(im);
}

double DemEngine::max_stable_dt(const Scene& s, const Charge& c) { return s.engine.dem.dt_fraction * make_contact_table(s, c).shortest_duration_s; }

double DemEngine::checked_dt(const Scene& s, const Charge& c, std::string* rule) {
  const DemSettings& d = s.engine.dem;
  const ContactTable table = make_contact_table(s, c);
  // Time step: the scene's if stable, otherwise refused; 0 = dt_fraction x the shortest contact.
  const double dt_max = d.dt_fraction * table.shortest_duration_s;
  const std::string limit = "engine.dem.dt_fraction (" + num(d.dt_fraction) + ") x the shortest contact duration (" + num(table.shortest_duration_s) +
                            " s, " + pair_type_name(table.shortest_pair) + " contact of the lightest particles) = " + num(dt_max) + " s";
  if (s.engine.dt_s > 0) {
    if (s.engine.dt_s > dt_max && !d.allow_unstable_dt)
      throw InputError(s.where("engine.dt_s") + ": engine.dt_s: " + num(s.engine.dt_s) + " s is above the stable limit of the DEM engine, " + limit +
                       "; allowed: 0 (automatic) or a value <= " + num(dt_max) + " s (engine.dem.allow_unstable_dt = true runs it anyway)");
    if (rule) *rule = "scene engine.dt_s (stable limit " + limit + ")";
    return s.engine.dt_s;
  }
  if (rule) *rule = "auto: " + limit;
  return dt_max;
}

DemEngine::Impl::Impl(const Scene& s, const Charge& c)
    : scene(s), table(make_contact_table(s, c)), geo(make_drum_geometry(s)), pairs({}, 1, Vec::Zero(), Vec::Zero()), walls(geo, 0) {
  const DemSettings& d = s.engine.dem;
  dt = DemEngine::checked_dt(s, c, &dt_rule);
  threads = d.threads > 0 ? d.threads : omp_get_max_threads();
  // Tiny charges run on one thread (a fork costs more than the work); otherwise the tuner picks per step.
  tuner = TeamTuner(c.particles.size() >= 256 ? threads : 1, d.thread_policy == "adaptive");

  // Particles.
  frame.props = make_props(c);
  const ParticleProps& P = *frame.props;
  const int n = int(P.size());
  radius = P.radius_m;
  mass = P.mass_kg;
  inertia = P.inertia_kg_m2;
  inv_mass.resize(n);
  inv_inertia.resize(n);
  inv_radius.resize(n);
  species.resize(n);
  shell_law.resize(n);
  end_law.resize(n);
  damp_shell.resize(n);
  damp_end.resize(n);
  double r_min = n ? radius[0] : 0.01, r_max = r_min;
  for (int i = 0; i < n; ++i) {
    inv_mass[i] = 1 / mass[i];
    inv_inertia[i] = 1 / inertia[i];
    inv_radius[i] = 1 / radius[i];
    species[i] = static_cast<std::uint8_t>(P.species[i]);
    shell_law[i] = static_cast<std::uint8_t>(wall_pair(P.species[i], WallKind::Shell));
    end_law[i] = static_cast<std::uint8_t>(wall_pair(P.species[i], WallKind::EndWall));
    damp_shell[i] = table[wall_pair(P.species[i], WallKind::Shell)].damping_N_s_m(mass[i]);
    damp_end[i] = table[wall_pair(P.species[i], WallKind::EndWall)].damping_N_s_m(mass[i]);
    r_min = std::min(r_min, radius[i]);
    r_max = std::max(r_max, radius[i]);
  }
  frame.position_m.resize(n);
  frame.velocity_m_s.resize(n);
  frame.omega_rad_s.assign(n, Vec::Zero());
  for (int i = 0; i < n; ++i) frame.omega_rad_s[i] = c.particles[i].omega_rad_s;
  for (int i = 0; i < n; ++i) {
    frame.position_m[i] = c.particles[i].position_m;
    frame.velocity_m_s[i] = c.particles[i].velocity_m_s;
  }
  frame.contacts.assign(n, 0);
  frame.ball_wall_contacts.assign(n, 0);
  frame.time_s = s.start_time_s();
  frame.dt_s = dt;
  force.assign(n, Vec::Zero());
  torque.assign(n, Vec::Zero());
  v_pred = frame.velocity_m_s;
  w_pred = frame.omega_rad_s;
  own_force.resize(n);
  own_torque.resize(n);
  own_contacts.resize(n);
  own_ball_wall.resize(n);
  wall_torque_x.resize(n);
  overlap_rel.resize(n);
  overlap_m.resize(n);
  collect = s.outputs.collision_spectrum;
  frame.collisions.recorded = collect;
  frame.collisions.dissipation_split = collect;
  if (collect) {
    thread_impacts.resize(size_t(std::max(threads, 1)));
    own_dissipated.assign(n, {});
  }

  // Lists: skin 0.25 x the smallest radius unless set; the grid covers the drum with its staves.
  skin = d.skin_m > 0 ? d.skin_m : 0.25 * r_min;
  const double E = geo.shell_corner_radius_m() + geo.stave_thickness_m;
  pairs = NeighborList(radius, skin, Vec(-geo.half_length_m, -E, -E), Vec(geo.half_length_m, E, E));
  walls = DemWalls(geo, r_max + skin);
  walls.set_angle(0);
  rebuild();
  evaluate(true);
}

void DemEngine::Impl::rebuild() {
  const int team = tuner.team();
  const auto& x = frame.position_m;
  const int n = int(x.size());
  x_ref = x;
  phi_ref = frame.drum_angle_rad;
  // Pairs: carry springs and touching flags over to the new entries; damping per pair from m*.
  pairs.build(x, team);
  {
    const auto& prev = pairs.previous_entry();
    const std::int32_t m = std::int32_t(pairs.size());
    std::vector<PairSlot> s2(m);
    std::vector<std::uint8_t> t2(m);
#pragma omp parallel for num_threads(team) schedule(static, 64) if (team > 1)
    for (int i = 0; i < n; ++i)
      for (std::int32_t k = pairs.row_begin(i); k < pairs.row_end(i); ++k) {
        const std::int32_t p = prev[k];
        const int j = pairs.partner(k);
        if (p >= 0) {
          s2[k] = slot[p];
          t2[k] = touching[p];
        } else {
          const double m_eff = mass[i] * mass[j] / (mass[i] + mass[j]);
          s2[k] = PairSlot{Vec::Zero(), table.law[species[i] + species[j]].damping_N_s_m(m_eff)};
          t2[k] = 0;
        }
      }
    slot.swap(s2);
    touching.swap(t2);
    out.resize(m);
  }
  // Walls likewise.
  wall_list.build(walls, x, radius, skin, team);
  {
    const auto& prev = wall_list.previous_entry();
    const size_t m = wall_list.size();
    std::vector<Vec> s2(m);
    std::vector<std::uint8_t> t2(m);
#pragma omp parallel for num_threads(team) schedule(static, 64) if (team > 1)
    for (int i = 0; i < n; ++i)
      for (std::int32_t k = wall_list.row_begin(i); k < wall_list.row_end(i); ++k) {
        s2[k] = prev[k] >= 0 ? wall_spring[prev[k]] : Vec::Zero();
        t2[k] = prev[k] >= 0 ? wall_touching[prev[k]] : 0;
      }
    wall_spring.swap(s2);
    wall_touching.swap(t2);
    wall_hit.resize(m);
    wall_normal.resize(m);
    wall_tangential.resize(m);
  }
  size_work_slots();
}

void DemEngine::Impl::size_work_slots() {
  if (!collect) return;
  pair_work.resize(pairs.size());
  wall_work.resize(wall_list.size());
}

void DemEngine::Impl::kick_drift() {
  const int team = tuner.team();
  auto& x = frame.position_m;
  auto& v = frame.velocity_m_s;
  auto& w = frame.omega_rad_s;
  const int n = int(x.size());
  const double h = 0.5 * dt;
  double disp2 = 0;
  // Half kick with the last forces, drift, predicted end-of-step velocities; largest move since the build.
#pragma omp parallel for num_threads(team) schedule(static) reduction(max : disp2) if (team > 1)
  for (int i = 0; i < n; ++i) {
    const Vec a = force[i] * inv_mass[i], al = torque[i] * inv_inertia[i];
    v[i] += h * a;
    w[i] += h * al;
    x[i] += dt * v[i];
    v_pred[i] = v[i] + h * a;
    w_pred[i] = w[i] + h * al;
    disp2 = std::max(disp2, (x[i] - x_ref[i]).squaredNorm());
  }
  // Rebuild when a pair may have closed the skin (each partner moved skin/2) or a particle and a wall
  // (the particle's move plus the wall's turn reach the skin). A non-finite move also rebuilds.
  const double disp = std::sqrt(disp2);
  const double wall_move = walls.max_radius_m() * std::abs(frame.drum_angle_rad - phi_ref);
  if (!(disp <= 0.5 * skin) || !(disp + wall_move <= skin)) rebuild();
}

template <bool C>
DemEngine::Impl::RowSum DemEngine::Impl::pair_row(int i, double spring_dt, RowCollect* c) {
  RowSum r;
  const auto& x = frame.position_m;
  const auto& v = frame.velocity_m_s;
  const auto& w = frame.omega_rad_s;
  const std::int32_t* partner = pairs.partners();
  const Vec xi = x[i], vhi = v[i], vpi = v_pred[i], whi = w[i], wpi = w_pred[i];
  const double ri = radius[i], inv_ri = inv_radius[i];
  const int si = species[i];
  const std::uint8_t i_ball = species[i] == kBall;
  ContactKinematics kin;
  ContactForce cf;
  for (std::int32_t k = pairs.row_begin(i); k < pairs.row_end(i); ++k) {
    const int j = partner[k];
    const Vec d = xi - x[j];
    const double cut = ri + radius[j];
    const double d2 = d.squaredNorm();
    if (!(d2 < cut * cut)) {
      if (touching[k]) {
        // A spring left at separation is lost.
        if constexpr (C) c->dissipated[si + species[j]] += 0.5 * table.law[si + species[j]].kt_N_m * slot[k].spring.squaredNorm();
        touching[k] = 0;
        slot[k].spring.setZero();
      }
      continue;
    }
    // Contact point in the middle of the overlap: levers r - overlap/2 from both centres.
    const double dist = std::sqrt(d2);
    kin.n = d / dist;
    kin.overlap_m = cut - dist;
    const double li = ri - 0.5 * kin.overlap_m, lj = radius[j] - 0.5 * kin.overlap_m;
    kin.v_half = (vhi - v[j]) - (li * whi + lj * w[j]).cross(kin.n);
    kin.v_pred = (vpi - v_pred[j]) - (li * wpi + lj * w_pred[j]).cross(kin.n);
    kin.w_pred = wpi - w_pred[j];
    const ContactLaw& law = table.law[si + species[j]];  // BallBall, BallCoal, CoalCoal = 0, 1, 2
    const double i_eff = law.rolling_m > 0 ? inertia[i] * inertia[j] / (inertia[i] + inertia[j]) : 0.0;
    PairSlot& ps = slot[k];
    contact_force<C>(law, ps.damping, i_eff, dt, spring_dt, !touching[k], kin, ps.spring, cf);
    if constexpr (C) {
      c->dissipated[si + species[j]] += cf.spring_release_J;
      pair_work[k] = PairWork{cf.dissipative, cf.rolling, kin.n, li, lj};
      if (!touching[k]) record_impact(*c, PairType(si + species[j]), i, j, kin, mass[i] * mass[j] / (mass[i] + mass[j]));
    }
    touching[k] = 1;
    const Vec nxt = kin.n.cross(cf.tangential);
    r.force += cf.force;
    r.torque += cf.rolling - li * nxt;
    out[k].force = cf.force;
    out[k].torque = -lj * nxt - cf.rolling;
    out[k].owner_is_ball = i_ball;
    ++r.contacts;
    r.heavy += species[j] == kBall;
    const double rel = kin.overlap_m * std::max(inv_ri, inv_radius[j]);
    if (rel > r.overlap_rel) r.overlap_rel = rel, r.overlap_m = kin.overlap_m;
  }
  return r;
}

template <bool C>
DemEngine::Impl::RowSum DemEngine::Impl::wall_row(int i, double spring_dt, RowSum r, RowCollect* c) {
  const Vec xi = frame.position_m[i], vhi = frame.velocity_m_s[i], vpi = v_pred[i], whi = frame.omega_rad_s[i], wpi = w_pred[i];
  const double ri = radius[i], inv_ri = inv_radius[i];
  const double wd = frame.drum_speed_rad_s;
  const Vec drum_omega(-wd, 0, 0);
  ContactKinematics kin;
  ContactForce cf;
  WallHit hit;
  for (std::int32_t k = wall_list.row_begin(i); k < wall_list.row_end(i); ++k) {
    const int wall = wall_list.wall(k);
    if (!walls.touch(wall, xi, ri, hit)) {
      if (wall_touching[k]) {
        if constexpr (C) {
          const int t = walls.kind(wall) == WallKind::Shell ? shell_law[i] : end_law[i];
          c->dissipated[t] += 0.5 * table.law[t].kt_N_m * wall_spring[k].squaredNorm();
        }
        wall_touching[k] = 0;
        wall_spring[k].setZero();
      }
      continue;
    }
    // The wall point moves with the drum: omega x p, omega = (-wd, 0, 0).
    const Vec& p = hit.point;
    const Vec a = p - xi;
    const Vec vw(0, wd * p.z(), -wd * p.y());
    kin.n = hit.normal;
    kin.overlap_m = hit.overlap_m;
    kin.v_half = vhi + whi.cross(a) - vw;
    kin.v_pred = vpi + wpi.cross(a) - vw;
    kin.w_pred = wpi - drum_omega;
    const WallKind kind = walls.kind(wall);
    const int type = kind == WallKind::Shell ? shell_law[i] : end_law[i];
    const ContactLaw& law = table.law[type];
    const double cn = kind == WallKind::Shell ? damp_shell[i] : damp_end[i];
    contact_force<C>(law, cn, inertia[i], dt, spring_dt, !wall_touching[k], kin, wall_spring[k], cf);
    if constexpr (C) {
      c->dissipated[type] += cf.spring_release_J;
      wall_work[k] = WallWork{cf.dissipative, cf.rolling, a, vw, std::uint8_t(type)};
      if (!wall_touching[k]) record_impact(*c, PairType(type), i, -1, kin, mass[i]);
    }
    wall_touching[k] = 1;
    r.force += cf.force;
    r.torque += a.cross(cf.tangential) + cf.rolling;
    // Torque on the drum about the axis: p x (-F) and the rolling couple's reaction.
    r.drum_torque_x -= p.y() * cf.force.z() - p.z() * cf.force.y() + cf.rolling.x();
    wall_hit[k] = hit;
    wall_normal[k] = cf.normal;
    wall_tangential[k] = cf.tangential;
    ++r.contacts;
    ++r.heavy;
    const double rel = hit.overlap_m * inv_ri;
    if (rel > r.overlap_rel) r.overlap_rel = rel, r.overlap_m = hit.overlap_m;
  }
  return r;
}

template <bool C>
void DemEngine::Impl::owner_pass(int i, double spring_dt) {
  RowCollect c;
  if constexpr (C) c.impacts = &thread_impacts[size_t(omp_get_thread_num())];
  const RowSum r = wall_row<C>(i, spring_dt, pair_row<C>(i, spring_dt, &c), &c);  // pairs first, then walls
  if constexpr (C) own_dissipated[i] = c.dissipated;
  own_force[i] = r.force;
  own_torque[i] = r.torque;
  own_contacts[i] = std::uint16_t(std::min(r.contacts, 65535));
  own_ball_wall[i] = std::uint16_t(std::min(r.heavy, 65535));
  wall_torque_x[i] = r.drum_torque_x;
  overlap_rel[i] = r.overlap_rel;
  overlap_m[i] = r.overlap_m;
}

void DemEngine::Impl::partner_pass(int j, bool initial) {
  const Vec gravity(0, 0, -scene.run.gravity_m_s2);
  const double h = 0.5 * dt;
  Vec f = own_force[j], t = own_torque[j];
  int count = own_contacts[j], heavy = own_ball_wall[j];
  for (std::int32_t m = pairs.incident_begin(j); m < pairs.incident_end(j); ++m) {
    const std::int32_t k = pairs.incident(m);
    if (!touching[k]) continue;
    f -= out[k].force;
    t += out[k].torque;
    ++count;
    heavy += out[k].owner_is_ball;
  }
  f += mass[j] * gravity;
  force[j] = f;
  torque[j] = t;
  frame.contacts[j] = std::uint16_t(std::min(count, 65535));
  frame.ball_wall_contacts[j] = std::uint16_t(std::min(heavy, 65535));
  if (!initial) {
    frame.velocity_m_s[j] += h * inv_mass[j] * f;
    frame.omega_rad_s[j] += h * inv_inertia[j] * t;
  }
}

void DemEngine::Impl::drum_torque_and_deepest_overlap(bool initial) {
  const int n = int(frame.position_m.size());
  double tx = 0;
  frame.max_overlap_rel = 0;
  frame.max_overlap_m = 0;
  frame.max_overlap_particle = -1;
  for (int i = 0; i < n; ++i) {
    tx += wall_torque_x[i];
    if (overlap_rel[i] > frame.max_overlap_rel) {
      frame.max_overlap_rel = overlap_rel[i];
      frame.max_overlap_m = overlap_m[i];
      frame.max_overlap_particle = i;
    }
  }
  frame.drum_torque_Nm = initial ? tx : 0.5 * (drum_torque_prev + tx);
  drum_torque_prev = tx;
}

void DemEngine::Impl::collect_wall_contacts() {
  const int n = int(frame.position_m.size());
  frame.wall_contacts.clear();
  for (int i = 0; i < n; ++i)
    for (std::int32_t k = wall_list.row_begin(i); k < wall_list.row_end(i); ++k) {
      if (!wall_touching[k]) continue;
      WallContact c;
      c.particle = i;
      c.wall = walls.kind(wall_list.wall(k));
      c.point_m = wall_hit[k].point;
      c.normal = wall_hit[k].normal;
      c.normal_impulse_Ns = wall_normal[k] * dt;
      c.tangential_impulse_Ns = wall_tangential[k] * dt;
      c.overlap_m = wall_hit[k].overlap_m;
      frame.wall_contacts.push_back(c);
    }
}

void DemEngine::Impl::work_pass(int i) {
  const auto& v = frame.velocity_m_s;
  const auto& w = frame.omega_rad_s;
  const Vec vi = v[i], wi = w[i];
  const int si = species[i];
  auto& d = own_dissipated[i];
  for (std::int32_t k = pairs.row_begin(i); k < pairs.row_end(i); ++k) {
    if (!touching[k]) continue;
    const int j = pairs.partner(k);
    const PairWork& p = pair_work[k];
    const Vec u = (vi - v[j]) - (p.li * wi + p.lj * w[j]).cross(p.n);
    d[si + species[j]] -= (p.force.dot(u) + p.torque.dot(wi - w[j])) * dt;
  }
  const Vec drum_omega(-frame.drum_speed_rad_s, 0, 0);
  for (std::int32_t k = wall_list.row_begin(i); k < wall_list.row_end(i); ++k) {
    if (!wall_touching[k]) continue;
    const WallWork& q = wall_work[k];
    const Vec u = vi + wi.cross(q.arm) - q.wall_velocity;
    d[q.type] -= (q.force.dot(u) + q.torque.dot(wi - drum_omega)) * dt;
  }
}

void DemEngine::Impl::gather_collisions() {
  CollisionStats& cs = frame.collisions;
  cs.impacts.clear();
  for (auto& l : thread_impacts) {
    cs.impacts.insert(cs.impacts.end(), l.begin(), l.end());
    l.clear();
  }
  // Each particle's impacts come from one thread in row order: a stable sort by particle fixes the order
  // whatever the split.
  std::stable_sort(cs.impacts.begin(), cs.impacts.end(), [](const Impact& a, const Impact& b) { return a.particle < b.particle; });
  cs.dissipated_J.fill(0.0);
  for (const auto& d : own_dissipated)
    for (int t = 0; t < kPairTypeCount; ++t) cs.dissipated_J[size_t(t)] += d[size_t(t)];
}

void DemEngine::Impl::evaluate(bool initial) {
  // The collision statistics are gathered when the scene asks, on the steps (not the initial evaluation).
  if (collect && !initial) {
    evaluate_passes<true>(initial);
    gather_collisions();
  } else {
    evaluate_passes<false>(initial);
  }
}

template <bool C>
void DemEngine::Impl::evaluate_passes(bool initial) {
  const int team = tuner.team();
  const int n = int(frame.position_m.size());
  const double spring_dt = initial ? 0.0 : dt;
#pragma omp parallel num_threads(team) if (team > 1)
  {
    // Owner pass: each particle's row of pairs and its walls. Pair results go to the pair's slots.
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) owner_pass<C>(i, spring_dt);
      // Partner pass: add the pairs each particle is partner in (ascending entry order), gravity, and kick.
#pragma omp for schedule(static)
    for (int j = 0; j < n; ++j) partner_pass(j, initial);
    // Collision statistics: the contacts' dissipative work with the velocities the kick just completed.
    if constexpr (C) {
#pragma omp for schedule(static)
      for (int i = 0; i < n; ++i) work_pass(i);
    }
  }
  // Sequential, in a fixed order: drum torque, deepest overlap, wall contacts.
  drum_torque_and_deepest_overlap(initial);
  collect_wall_contacts();
}

double DemEngine::Impl::elastic_energy() const {
  const auto& x = frame.position_m;
  double e = 0;
  for (int i = 0; i < int(x.size()); ++i) {
    for (std::int32_t k = pairs.row_begin(i); k < pairs.row_end(i); ++k) {
      const int j = pairs.partner(k);
      const double overlap = radius[i] + radius[j] - (x[i] - x[j]).norm();
      if (overlap <= 0) continue;
      const ContactLaw& law = table.law[species[i] + species[j]];
      e += 0.5 * law.kn_N_m * overlap * overlap + 0.5 * law.kt_N_m * slot[k].spring.squaredNorm();
    }
    WallHit hit;
    for (std::int32_t k = wall_list.row_begin(i); k < wall_list.row_end(i); ++k) {
      const int wall = wall_list.wall(k);
      if (!walls.touch(wall, x[i], radius[i], hit)) continue;
      const ContactLaw& law = table[wall_pair(Species(species[i]), walls.kind(wall))];
      e += 0.5 * law.kn_N_m * hit.overlap_m * hit.overlap_m + 0.5 * law.kt_N_m * wall_spring[k].squaredNorm();
    }
  }
  return e;
}

DemEngine::DemEngine(const Scene& s, const Charge& c) : impl_(std::make_unique<Impl>(s, c)) {}
DemEngine::~DemEngine() = default;

void DemEngine::step() {
  Impl& m = *impl_;
  const double t0 = m.frame.time_s;
  m.tuner.start_step();
  // The drum turns at the speed of the step's midpoint (as in the Bullet engine), to the end angle.
  advance_drum(m.frame, m.scene, m.dt);
  m.walls.set_angle(m.frame.drum_angle_rad);
  m.kick_drift();
  m.evaluate(false);
  m.tuner.end_step();
  m.frame.step += 1;
  m.frame.time_s = t0 + m.dt;
}

void DemEngine::save_state(StateWriter& w) const {
  const Impl& m = *impl_;
  w.put("dem.particles", std::uint64_t(m.frame.size()));
  save_frame(w, m.frame);
  w.put("dem.force_N", m.force);
  w.put("dem.torque_Nm", m.torque);
  w.put("dem.x_ref_m", m.x_ref);
  w.put("dem.phi_ref_rad", m.phi_ref);
  w.put("dem.pair_slots", m.slot);
  w.put("dem.pair_touching", m.touching);
  w.put("dem.wall_springs_m", m.wall_spring);
  w.put("dem.wall_touching", m.wall_touching);
  w.put("dem.drum_torque_prev_Nm", m.drum_torque_prev);
}

void DemEngine::restore_state(StateReader& r) {
  Impl& m = *impl_;
  const auto n = static_cast<long long>(m.frame.size());
  if (r.value<std::uint64_t>("dem.particles") != std::uint64_t(n)) r.fail("dem.particles", "another particle count than this scene's charge");
  restore_frame(r, m.frame);
  if (std::abs(m.frame.dt_s - m.dt) > 1e-15 * m.dt) r.fail("frame.dt_s", "written with another time step than this scene gives");
  r.get("dem.force_N", m.force, n);
  r.get("dem.torque_Nm", m.torque, n);
  r.get("dem.x_ref_m", m.x_ref, n);
  r.get("dem.phi_ref_rad", m.phi_ref);
  // The lists as they were built: from the build's positions with the walls at the build's angle. The
  // build is a function of those alone, so the entries come in the saved order.
  m.walls.set_angle(m.phi_ref);
  const int team = m.tuner.team();
  m.pairs.build(m.x_ref, team);
  m.wall_list.build(m.walls, m.x_ref, m.radius, m.skin, team);
  r.get("dem.pair_slots", m.slot, (long long)m.pairs.size());
  r.get("dem.pair_touching", m.touching, (long long)m.pairs.size());
  r.get("dem.wall_springs_m", m.wall_spring, (long long)m.wall_list.size());
  r.get("dem.wall_touching", m.wall_touching, (long long)m.wall_list.size());
  r.get("dem.drum_torque_prev_Nm", m.drum_torque_prev);
  m.out.resize(m.pairs.size());
  m.wall_hit.resize(m.wall_list.size());
  m.wall_normal.resize(m.wall_list.size());
  m.wall_tangential.resize(m.wall_list.size());
  m.size_work_slots();
  m.walls.set_angle(m.frame.drum_angle_rad);
}

const Frame& DemEngine::frame() const { return impl_->frame; }
const ContactTable& DemEngine::contact_table() const { return impl_->table; }
double DemEngine::elastic_energy_J() const { return impl_->elastic_energy(); }
long DemEngine::list_builds() const { return impl_->pairs.builds(); }

EngineInfo DemEngine::info() const {
  const Impl& m = *impl_;
  EngineInfo i;
  i.name = "dem";
  i.precision = "float64";
  i.threads = m.threads;
  i.dt_s = m.dt;
  i.dt_rule = m.dt_rule;
  const DemSettings& d = m.scene.engine.dem;
  const ContactLaw& bb = m.table[PairType::BallBall];
  const ContactLaw& bw = m.table[PairType::BallWall];
  std::ostringstream o;
  o << "linear spring-dashpot, no attraction; " << m.table.stiffness_rule << "; k_n ball_ball=" << num(bb.kn_N_m)
    << " N/m ball_wall=" << num(bw.kn_N_m) << " N/m; tangential_ratio=" << d.tangential_ratio << " gamma ball_ball=" << num(bb.gamma)
    << " ball_wall=" << num(bw.gamma) << "; dt_fraction=" << d.dt_fraction << " skin_m=" << num(m.skin) << " threads=" << m.threads
    << " thread_policy=" << d.thread_policy;
  i.settings = o.str();
  return i;
}

}  // namespace millsim
