// DemEngine: the passes of one step (method in engine/dem/dem_engine.h, state in engine/dem/dem_engine_impl.h).
#include "engine/dem/dem_engine_impl.h"

#include <algorithm>
#include <bit>
#include <cmath>
#if defined(__x86_64__)
#include <cpuid.h>
#endif

#include "engine/frame_totals.h"

namespace millsim {

using dem_detail::kBall;

namespace {

/// Whether the CPU has PREFETCHW (CPUID 0x80000001, ECX bit 8: every AMD64 CPU, Intel since Broadwell).
bool cpu_has_prefetchw() {
#if defined(__x86_64__)
  unsigned a = 0, b = 0, c = 0, d = 0;
  return __get_cpuid(0x80000001, &a, &b, &c, &d) && (c & (1u << 8)) != 0;
#else
  return true;  // __builtin_prefetch below
#endif
}
const bool kHavePrefetchw = cpu_has_prefetchw();

/// Asks for the cache line of p with intent to write, so that a line another core has read since it was
/// last written here is claimed ahead of the store (only where kHavePrefetchw).
inline void prefetch_for_write(const void* p) {
#if defined(__x86_64__)
  asm volatile("prefetchw %0" : : "m"(*static_cast<const char*>(p)));
#else
  __builtin_prefetch(p, 1);
#endif
}

/// Particles ahead that the streaming loops prefetch.
constexpr int kAhead = 16;

}  // namespace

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

// The per-contact helpers below run on every contact of both owner passes: inlined, as the loops they came from.
[[gnu::always_inline]] inline DemEngine::Impl::WallKinematics DemEngine::Impl::wall_kinematics(int i, const WallHit& hit) const {
  // The wall point moves with the drum: omega x p, omega = (-wd, 0, 0).
  const double wd = frame.drum_speed_rad_s;
  const Vec& p = hit.point;
  WallKinematics k;
  k.arm = p - x[i];
  k.wall_velocity = Vec(0, wd * p.z(), -wd * p.y());
  k.kin.n = hit.normal;
  k.kin.overlap_m = hit.overlap_m;
  k.kin.v_half = v[i] + w[i].cross(k.arm) - k.wall_velocity;
  k.kin.v_pred = v_pred[i] + w_pred[i].cross(k.arm) - k.wall_velocity;
  k.kin.w_pred = w_pred[i] - Vec(-wd, 0, 0);
  return k;
}

// The deeper of the row's deepest overlap and this one (relative overlap rel, 1; overlap m), as selects: a
// branch on it is a coin toss from the second contact of a row on.
template <class Row>
[[gnu::always_inline]] inline void keep_deeper(Row& r, double rel, double overlap_m) {
  const bool deeper = rel > r.overlap_rel;
  r.overlap_m = deeper ? overlap_m : r.overlap_m;
  r.overlap_rel = deeper ? rel : r.overlap_rel;
}

[[gnu::always_inline]] inline void DemEngine::Impl::add_pair(RowSum& r, int i, std::int32_t k, const Vec& force, const Vec& torque_i,
                                                             const Vec& torque_j, double overlap, OverlapHistogram& overlaps) {
  const int j = pairs.partner(k);
  touching[k] = 1;
  r.force += force;
  r.torque += torque_i;
  PairOut& o = out[size_t(pairs.incident_position(k))];
  o.force = force;
  o.torque = torque_j;
  o.owner_is_ball = species[i] == kBall;
  o.touching = 1;
  ++r.contacts;
  r.heavy += species[j] == kBall;
  const double rel = overlap * std::max(inv_radius[i], inv_radius[j]);
  keep_deeper(r, rel, overlap);
  overlaps.add(PairType(species[i] + species[j]), rel);  // BallBall, BallCoal, CoalCoal = 0, 1, 2
}

[[gnu::always_inline]] inline void DemEngine::Impl::add_pair_field(RowSum& r, std::int32_t k, double fn, double li, double lj) {
  // The force on the owner is fn along n (from the partner to the owner); its lever is -li n, so -l.F = li fn (and
  // lj fn for the partner, on which -F acts at +lj n).
  const double a = std::abs(fn);
  r.normal_N += a;
  r.lever_fn_Nm += li * fn;
  pair_field[size_t(pairs.incident_position(k))] = dem_detail::PairFieldRecord{a, lj * fn};
}

[[gnu::always_inline]] inline void DemEngine::Impl::drop_pair(std::int32_t k) {
  touching[k] = 0;
  out[size_t(pairs.incident_position(k))].touching = 0;
  slot[k].spring.setZero();
}

[[gnu::always_inline]] inline void DemEngine::Impl::add_wall(RowSum& r, int i, std::int32_t k, const WallHit& hit, const Vec& force,
                                                             const Vec& tangential, const Vec& rolling, double normal,
                                                             dem_detail::ThreadOutput& out) {
  const Vec& p = hit.point;
  wall_touching[k] = 1;
  r.force += force;
  r.torque += (p - x[i]).cross(tangential) + rolling;
  // Torque on the drum about the axis: p x (-F) and the rolling couple's reaction.
  r.drum_torque_x -= p.y() * force.z() - p.z() * force.y() + rolling.x();
  // The frame's record of it (the impulses of this, the step's last, evaluation).
  WallContact& c = out.list.emplace_back();
  c.particle = id[i];
  c.wall = walls.kind(wall_list.wall(k));
  c.point_m = p;
  c.normal = hit.normal;
  c.normal_impulse_Ns = normal * dt;
  c.tangential_impulse_Ns = tangential * dt;
  c.overlap_m = hit.overlap_m;
  ++r.contacts;
  ++r.heavy;
  if (fields) {
    r.normal_N += std::abs(normal);
    r.lever_fn_Nm -= (p - x[i]).dot(force);
  }
  keep_deeper(r, hit.overlap_m * inv_radius[i], hit.overlap_m);
  out.overlaps.add(PairType(wall_type(i, c.wall)), hit.overlap_m * inv_radius[i]);
}

void DemEngine::Impl::kick_drift() {
  const double t0 = omp_get_wtime();
  const int team = tuner.team();
  const double h = 0.5 * dt;
  double disp2 = 0;
  // Half kick with the last forces, drift, predicted end-of-step velocities; largest move since the build.
  const bool prefetch = kHavePrefetchw && team > 1;
  // Each thread's range of the force passes, so that a thread stores the lines its passes read next.
#pragma omp parallel num_threads(team) reduction(max : disp2) if (team > 1)
  {
    const int tid = omp_get_thread_num(), end = range_begin(tid + 1, team);
    for (int i = range_begin(tid, team); i < end; ++i) {
      // On two or more threads the frame's gather has read most of these lines from the other core, so each
      // first store would wait for that core to give the line up; claimed ahead, the waits overlap (on two
      // threads the drift then costs about what it does on one: docs/benchmark.md, "The DEM:
      // where a step's time goes").
      if (prefetch && i + kAhead < end) {
        const int p = i + kAhead;
        prefetch_for_write(&x[p]);
        prefetch_for_write(&v[p]);
        prefetch_for_write(&w[p]);
      }
      const Vec a = force[i] * inv_mass[i], al = torque[i] * inv_inertia[i];
      v[i] += h * a;
      w[i] += h * al;
      x[i] += dt * v[i];
      v_pred[i] = v[i] + h * a;
      w_pred[i] = w[i] + h * al;
      disp2 = std::max(disp2, (x[i] - x_ref[i]).squaredNorm());
    }
  }
  // Rebuild when a pair may have closed the skin (each partner moved skin/2) or a particle and a wall
  // (the particle's move plus the wall's turn reach the skin). A non-finite move also rebuilds.
  const double disp = std::sqrt(disp2);
  const double wall_move = walls.max_radius_m() * std::abs(frame.drum_angle_rad - phi_ref);
  const double t1 = omp_get_wtime();
  phases.drift_s += t1 - t0;
  if (!(disp <= 0.5 * skin) || !(disp + wall_move <= skin)) {
    rebuild();
    phases.rebuild_s += omp_get_wtime() - t1;
  }
}

template <bool C>
DemEngine::Impl::RowSum DemEngine::Impl::pair_row(int i, double spring_dt, RowCollect* c, OverlapHistogram& overlaps) {
  RowSum r;
  const std::int32_t* partner = pairs.partners();
  const Vec xi = x[i], vhi = v[i], vpi = v_pred[i], whi = w[i], wpi = w_pred[i];
  const double ri = radius[i];
  const int si = species[i];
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
        if constexpr (C) {
          const ContactLaw& law = table.law[si + species[j]];
          c->dissipated[si + species[j]] += 0.5 * law.kt_coeff * law.pair_geometry(ri, radius[j]) * slot[k].spring.squaredNorm();
        }
        drop_pair(k);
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
    const double i_eff = law.rolling_m > 0 ? rolling_inertia(i, j) : 0.0;
    const double g = law.pair_geometry(ri, radius[j]);
    PairSlot& ps = slot[k];
    contact_force<C>(law, law.kn_coeff * g, law.kt_coeff * g, ps.damping, i_eff, dt, spring_dt, !touching[k], kin, ps.spring, cf);
    if constexpr (C) {
      c->dissipated[si + species[j]] += cf.spring_release_J;
      pair_work[k] = PairWork{cf.dissipative, cf.rolling, kin.n, li, lj};
      if (!touching[k]) record_impact(*c, PairType(si + species[j]), i, j, kin, mass[i] * mass[j] / (mass[i] + mass[j]));
    }
    const Vec nxt = kin.n.cross(cf.tangential);
    add_pair(r, i, k, cf.force, cf.rolling - li * nxt, -lj * nxt - cf.rolling, kin.overlap_m, overlaps);
    if (fields) add_pair_field(r, k, cf.force.dot(kin.n), li, lj);
  }
  return r;
}

template <bool C>
DemEngine::Impl::RowSum DemEngine::Impl::wall_row(int i, double spring_dt, RowSum r, RowCollect* c, dem_detail::ThreadOutput& out) {
  const Vec xi = x[i];
  const double ri = radius[i];
  ContactForce cf;
  WallHit hit;
  for (std::int32_t k = wall_list.row_begin(i); k < wall_list.row_end(i); ++k) {
    const int wall = wall_list.wall(k);
    const WallKind kind = walls.kind(wall);
    if (!walls.touch(wall, xi, ri, hit)) {
      if (wall_touching[k]) {
        if constexpr (C) {
          const int t = wall_type(i, kind);
          c->dissipated[t] += 0.5 * table.law[t].kt_coeff * table.law[t].wall_geometry(ri) * wall_spring[k].squaredNorm();
        }
        wall_touching[k] = 0;
        wall_spring[k].setZero();
      }
      continue;
    }
    const WallKinematics wk = wall_kinematics(i, hit);
    const int type = wall_type(i, kind);
    const ContactLaw& law = table.law[type];
    const double g = law.wall_geometry(ri);
    contact_force<C>(law, law.kn_coeff * g, law.kt_coeff * g, wall_damping(i, kind), rolling_inertia(i), dt, spring_dt, !wall_touching[k], wk.kin,
                     wall_spring[k], cf);
    if constexpr (C) {
      c->dissipated[type] += cf.spring_release_J;
      wall_work[k] = WallWork{cf.dissipative, cf.rolling, wk.arm, wk.wall_velocity, std::uint8_t(type)};
      if (!wall_touching[k]) record_impact(*c, PairType(type), i, -1, wk.kin, mass[i]);
    }
    add_wall(r, i, k, hit, cf.force, cf.tangential, cf.rolling, cf.normal, out);
  }
  return r;
}

template <bool C>
void DemEngine::Impl::owner_pass(int i, double spring_dt, dem_detail::ThreadOutput& out) {
  RowCollect c;
  if constexpr (C) c.impacts = &thread_impacts[size_t(omp_get_thread_num())];
  const RowSum r = wall_row<C>(i, spring_dt, pair_row<C>(i, spring_dt, &c, out.overlaps), &c, out);  // pairs first, then walls
  if constexpr (C) own_dissipated[i] = c.dissipated;
  store_own(i, r);
}

void DemEngine::Impl::store_own(int i, const RowSum& r) {
  own_force[i] = r.force;
  own_torque[i] = r.torque;
  own_contacts[i] = std::uint16_t(std::min(r.contacts, 65535));
  own_ball_wall[i] = std::uint16_t(std::min(r.heavy, 65535));
  wall_torque_x[i] = r.drum_torque_x;
  overlap_rel[i] = r.overlap_rel;
  overlap_m[i] = r.overlap_m;
  if (fields) own_normal[i] = r.normal_N, own_lever_fn[i] = r.lever_fn_Nm;
}

namespace {

/// Vector u into fields f, f + 1, f + 2 of contact q of a batch, and back.
[[gnu::always_inline]] inline void put3(dem_detail::ContactBatch& a, int f, int q, const Eigen::Vector3d& u) {
  a[f][q] = u.x(), a[f + 1][q] = u.y(), a[f + 2][q] = u.z();
}
[[gnu::always_inline]] inline Eigen::Vector3d get3(const dem_detail::ContactBatch& a, int f, int q) {
  return Eigen::Vector3d(a[f][q], a[f + 1][q], a[f + 2][q]);
}

/// Runs `kernel` over the batch's first n contacts, padded to whole lanes.
template <class Kernel>
[[gnu::always_inline]] inline void run_batch(dem_detail::ContactBatch& b, int n, Kernel kernel, double dt, double spring_dt, bool hertz) {
  constexpr int kLanes = dem_detail::ContactBatch::kLanes;
  if (n <= 0) return;
  const int lanes = (n + kLanes - 1) / kLanes * kLanes;
  b.pad(n - 1, lanes);
  kernel(b, lanes, dt, spring_dt, hertz);
}

}  // namespace

[[gnu::always_inline]] inline void DemEngine::Impl::size_owner_scratch(int pair_entries, int wall_entries, dem_detail::OwnerScratch& s) {
  constexpr int kLanes = dem_detail::ContactBatch::kLanes;
  dem_detail::ContactBatch &b = s.pair, &bw = s.wall;
  b.reserve(pair_entries + kLanes);
  bw.reserve(wall_entries + kLanes);
  if (int(s.entry.size()) < b.capacity()) s.entry.resize(size_t(b.capacity())), s.owner.resize(size_t(b.capacity()));
  if (int(s.wall_entry.size()) < bw.capacity())
    s.wall_entry.resize(size_t(bw.capacity())), s.wall_owner.resize(size_t(bw.capacity())), s.hit.resize(size_t(bw.capacity()));
}

[[gnu::always_inline]] inline int DemEngine::Impl::check_block_pairs(std::int32_t k0, std::int32_t k1, dem_detail::OwnerScratch& s) {
  const std::int32_t* partner = pairs.partners();
  const std::int32_t* pair_owner = pairs.owners();
  std::int32_t *entry = s.entry.data(), *owner = s.owner.data();
  int c = 0;
  for (std::int32_t k = k0; k < k1; ++k) {
    const int i = pair_owner[k], j = partner[k];
    const double cut = radius[i] + radius[j];
    const bool hit = (x[i] - x[j]).squaredNorm() < cut * cut;
    entry[c] = k;
    owner[c] = i;
    c += hit;
    // The gather below reads the touching entries' springs: ask for their lines now (in a 64 000-ball
    // drum the spring slots are ~11 MB, and the gather waited for each touching entry's).
    __builtin_prefetch(&slot[size_t(k)]);
    // One test of both flags (two tests compile to a second branch on the overlap, which the CPU guesses
    // as badly as the first).
    if ((unsigned(touching[k]) & unsigned(!hit)) != 0) {
      drop_pair(k);  // a spring left at separation is lost
    }
  }
  return c;
}

[[gnu::always_inline]] inline int DemEngine::Impl::check_block_walls(std::int32_t m0, std::int32_t m1, dem_detail::OwnerScratch& s) {
  const std::int32_t* wall_owner = wall_list.owners();
  int cw = 0;
  for (std::int32_t k = m0; k < m1; ++k) {
    const int i = wall_owner[k];
    const bool hit = walls.touch(wall_list.wall(k), x[i], radius[i], s.hit[size_t(cw)]);
    s.wall_entry[size_t(cw)] = k;
    s.wall_owner[size_t(cw)] = i;
    cw += hit;
    if ((unsigned(wall_touching[k]) & unsigned(!hit)) != 0) {
      wall_touching[k] = 0;
      wall_spring[k].setZero();
    }
  }
  return cw;
}

[[gnu::always_inline]] inline void DemEngine::Impl::gather_block_pairs(int c, dem_detail::OwnerScratch& s) {
  const std::int32_t* partner = pairs.partners();
  const std::int32_t *entry = s.entry.data(), *owner = s.owner.data();
  dem_detail::ContactBatch& b = s.pair;
  for (int q = 0; q < c; ++q) {
    const int k = entry[q], i = owner[q], j = partner[k];
    const Vec d = x[i] - x[j];
    const ContactLaw& law = table.law[species[i] + species[j]];
    put3(b, dem_detail::kDx, q, d);
    b[dem_detail::kD2][q] = d.squaredNorm(), b[dem_detail::kCut][q] = radius[i] + radius[j];
    b[dem_detail::kRi][q] = radius[i], b[dem_detail::kRj][q] = radius[j];
    put3(b, dem_detail::kVhX, q, v[i] - v[j]), put3(b, dem_detail::kWhiX, q, w[i]), put3(b, dem_detail::kWhjX, q, w[j]);
    put3(b, dem_detail::kVpX, q, v_pred[i] - v_pred[j]), put3(b, dem_detail::kWpiX, q, w_pred[i]), put3(b, dem_detail::kWpjX, q, w_pred[j]);
    put3(b, dem_detail::kSx, q, slot[k].spring);
    b[dem_detail::kCn][q] = slot[k].damping, b[dem_detail::kFresh][q] = touching[k] ? 0.0 : 1.0;
    const double g = law.pair_geometry(radius[i], radius[j]);
    b[dem_detail::kKn][q] = law.kn_coeff * g, b[dem_detail::kKt][q] = law.kt_coeff * g, b[dem_detail::kCtCn][q] = law.ct_over_cn;
    b[dem_detail::kMu][q] = law.friction, b[dem_detail::kRoll][q] = law.rolling_m;
    b[dem_detail::kIeff][q] = law.rolling_m > 0 ? rolling_inertia(i, j) : 0.0;
  }
}

[[gnu::always_inline]] inline void DemEngine::Impl::gather_block_walls(int cw, dem_detail::OwnerScratch& s) {
  dem_detail::ContactBatch& bw = s.wall;
  for (int q = 0; q < cw; ++q) {
    const int k = s.wall_entry[size_t(q)], i = s.wall_owner[size_t(q)];
    const WallKind kind = walls.kind(wall_list.wall(k));
    const ContactKinematics kin = wall_kinematics(i, s.hit[size_t(q)]).kin;
    const ContactLaw& law = table.law[wall_type(i, kind)];
    put3(bw, dem_detail::kWNx, q, kin.n);
    bw[dem_detail::kWOverlap][q] = kin.overlap_m;
    put3(bw, dem_detail::kWVhX, q, kin.v_half);
    put3(bw, dem_detail::kWVpX, q, kin.v_pred);
    put3(bw, dem_detail::kWWpX, q, kin.w_pred);
    put3(bw, dem_detail::kWSx, q, wall_spring[k]);
    bw[dem_detail::kWCn][q] = wall_damping(i, kind), bw[dem_detail::kWFresh][q] = wall_touching[k] ? 0.0 : 1.0;
    const double g = law.wall_geometry(radius[i]);
    bw[dem_detail::kWKn][q] = law.kn_coeff * g, bw[dem_detail::kWKt][q] = law.kt_coeff * g, bw[dem_detail::kWCtCn][q] = law.ct_over_cn;
    bw[dem_detail::kWMu][q] = law.friction, bw[dem_detail::kWRoll][q] = law.rolling_m, bw[dem_detail::kWIeff][q] = rolling_inertia(i);
  }
}

[[gnu::always_inline]] inline void DemEngine::Impl::sum_block(int i0, int i1, int c, int cw, dem_detail::OwnerScratch& s,
                                                              dem_detail::ThreadOutput& out) {
  const dem_detail::ContactBatch &b = s.pair, &bw = s.wall;
  const std::int32_t *entry = s.entry.data(), *owner = s.owner.data(), *partner = pairs.partners();
  s.rows.assign(size_t(i1 - i0), RowSum{});
  RowSum* rows = s.rows.data() - i0;
  for (int q = 0; q < c; ++q) {
    const int k = entry[q], i = owner[q];
    slot[k].spring = get3(b, dem_detail::kSx, q);
    const Vec f = get3(b, dem_detail::kFx, q);
    const double overlap = b[dem_detail::kOverlap][q];
    add_pair(rows[i], i, k, f, get3(b, dem_detail::kTix, q), get3(b, dem_detail::kTjx, q), overlap, out.overlaps);
    if (fields) {
      // pair_row's normal and levers from the same inputs, so that both kernels give the same bits.
      const Vec n = get3(b, dem_detail::kDx, q) / std::sqrt(b[dem_detail::kD2][q]);
      add_pair_field(rows[i], k, f.dot(n), radius[i] - 0.5 * overlap, radius[partner[k]] - 0.5 * overlap);
    }
  }
  for (int q = 0; q < cw; ++q) {
    const int k = s.wall_entry[size_t(q)], i = s.wall_owner[size_t(q)];
    wall_spring[k] = get3(bw, dem_detail::kWSx, q);
    add_wall(rows[i], i, k, s.hit[size_t(q)], get3(bw, dem_detail::kWFx, q), get3(bw, dem_detail::kWTx, q), get3(bw, dem_detail::kWRx, q),
             bw[dem_detail::kWFn][q], out);
  }
  for (int i = i0; i < i1; ++i) store_own(i, rows[i]);
}

void DemEngine::Impl::owner_block(int i0, int i1, double spring_dt, dem_detail::OwnerScratch& s, dem_detail::ThreadOutput& out) {
  const std::int32_t k0 = pairs.row_begin(i0), k1 = pairs.row_end(i1 - 1);
  const std::int32_t m0 = wall_list.row_begin(i0), m1 = wall_list.row_end(i1 - 1);
  size_owner_scratch(k1 - k0, m1 - m0, s);
  // The block's listed pairs, then its listed walls, each in one flat loop over the entries (each entry's
  // owner from the lists): the touching ones into the batches, the separated ones lose their springs. An
  // entry is written for every listed one and counted where it touches, so that no branch waits on the
  // test. (Nested in owners, each owner's loops ended at a count the CPU could not guess, five times a
  // particle, and ran slower: docs/benchmark.md, "The DEM: contact kernel and branches".)
  const int c = check_block_pairs(k0, k1, s);
  const int cw = check_block_walls(m0, m1, s);
  // Each touching pair's and wall contact's inputs.
  gather_block_pairs(c, s);
  gather_block_walls(cw, s);
  // The contact laws, four contacts at a time.
  run_batch(s.pair, c, dem_detail::pair_kernel, dt, spring_dt, hertz);
  run_batch(s.wall, cw, dem_detail::wall_kernel, dt, spring_dt, hertz);
  // Each owner's sums: its pairs in order (pair_row's), then its walls (wall_row's), added in flat loops over
  // the batches; the frame's wall contacts come in the same order as owner by owner.
  sum_block(i0, i1, c, cw, s, out);
}

void DemEngine::Impl::partner_pass(int j, bool initial) {
  const Vec gravity(0, 0, -scene.run.gravity_m_s2);
  const double h = 0.5 * dt;
  Vec f = own_force[j], t = own_torque[j];
  int count = own_contacts[j], heavy = own_ball_wall[j];
  // Every incident entry is added, a separated one's as +0 (its bits masked off): a branch on the flag
  // (a quarter of a ball bed's listed pairs touch) was guessed wrong so often that it took a large part of
  // the pass's samples (docs/benchmark.md, "The DEM: contact kernel and branches"). The sums are those of the touching
  // entries alone, bit for bit: f - (+0) is f, and
  // t + (+0) is t for every t but -0, which a sum that starts at +0 never is.
  const auto keep = [](const Vec& a, std::uint64_t mask) {
    return Vec(std::bit_cast<double>(std::bit_cast<std::uint64_t>(a.x()) & mask), std::bit_cast<double>(std::bit_cast<std::uint64_t>(a.y()) & mask),
               std::bit_cast<double>(std::bit_cast<std::uint64_t>(a.z()) & mask));
  };
  for (std::int32_t m = pairs.incident_begin(j); m < pairs.incident_end(j); ++m) {
    const PairOut& o = out[size_t(m)];
    const std::uint64_t mask = 0 - std::uint64_t(o.touching);  // touching is 0 or 1
    f -= keep(o.force, mask);
    t += keep(o.torque, mask);
    count += o.touching;
    heavy += o.owner_is_ball & o.touching;
  }
  if (fields) partner_fields(j, f);
  f += mass[j] * gravity;
  force[j] = f;
  torque[j] = t;
  contacts[j] = std::uint16_t(std::min(count, 65535));
  ball_wall_contacts[j] = std::uint16_t(std::min(heavy, 65535));
  if (!initial) {
    v[j] += h * inv_mass[j] * f;
    w[j] += h * inv_inertia[j] * t;
  }
}

void DemEngine::Impl::partner_fields(int j, const Vec& contact_force) {
  double normal = own_normal[j], lever_fn = own_lever_fn[j];
  for (std::int32_t m = pairs.incident_begin(j); m < pairs.incident_end(j); ++m)
    if (out[size_t(m)].touching) normal += pair_field[size_t(m)].normal_N, lever_fn += pair_field[size_t(m)].lever_fn_Nm;
  contact_force_N[j] = contact_force.norm();
  normal_force_N[j] = normal;
  pressure_Pa[j] = mean_stress_Pa(lever_fn, radius[j]);
}

DemEngine::Impl::EngineBlock DemEngine::Impl::engine_block(int b) const {
  EngineBlock e;
  const int i1 = std::min(int(x.size()), (b + 1) * kEngineBlock);
  for (int i = b * kEngineBlock; i < i1; ++i) {
    e.torque_x += wall_torque_x[i];
    if (overlap_rel[i] > e.overlap_rel) e.overlap_rel = overlap_rel[i], e.overlap_m = overlap_m[i], e.particle = i;
  }
  e.totals = engine_totals(b);
  return e;
}

FrameTotals DemEngine::Impl::engine_totals(int b) const {
  FrameTotals t;
  t.gravity_m_s2 = scene.run.gravity_m_s2;
  const int i1 = std::min(int(x.size()), (b + 1) * kEngineBlock);
  for (int i = b * kEngineBlock; i < i1; ++i)
    add_particle(t, id[i], mass[i], inertia[i], x[i], v[i], w[i], species[i] == kBall, ball_wall_contacts[i], contacts[i]);
  return t;
}

void DemEngine::Impl::add_up_totals() {
  frame.totals = FrameTotals{};
  frame.totals.gravity_m_s2 = scene.run.gravity_m_s2;
  for (const EngineBlock& e : engine_blocks) add_block(frame.totals, e.totals);
  frame.totals_valid = true;
}

void DemEngine::Impl::copy_frame_block(int b) {
  const int c0 = b * int(kFrameTotalsBlock), c1 = std::min(int(x.size()), c0 + int(kFrameTotalsBlock));
  for (int c = c0; c < c1; ++c) {
    const int i = at[c];
    frame.position_m[c] = x[i];
    frame.velocity_m_s[c] = v[i];
    frame.omega_rad_s[c] = w[i];
    frame.contacts[c] = contacts[i];
    frame.ball_wall_contacts[c] = ball_wall_contacts[i];
  }
  if (fields)
    for (int c = c0; c < c1; ++c) {
      const int i = at[c];
      frame.contact_force_N[c] = contact_force_N[i];
      frame.normal_force_N[c] = normal_force_N[i];
      frame.pressure_Pa[c] = pressure_Pa[i];
    }
}

void DemEngine::Impl::drum_torque_and_deepest_overlap(bool initial) {
  double tx = 0;
  frame.max_overlap_rel = 0;
  frame.max_overlap_m = 0;
  frame.max_overlap_particle = -1;
  for (const EngineBlock& e : engine_blocks) {
    tx += e.torque_x;
    if (e.overlap_rel > frame.max_overlap_rel) {
      frame.max_overlap_rel = e.overlap_rel;
      frame.max_overlap_m = e.overlap_m;
      frame.max_overlap_particle = id[size_t(e.particle)];
    }
  }
  frame.drum_torque_Nm = initial ? tx : 0.5 * (drum_torque_prev + tx);
  drum_torque_prev = tx;
}

void DemEngine::Impl::work_pass(int i) {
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
    for (Impact& im : l) {
      im.particle = id[im.particle];
      if (im.other >= 0) im.other = id[im.other];
    }
    cs.impacts.insert(cs.impacts.end(), l.begin(), l.end());
    l.clear();
  }
  // Each particle's impacts come from one thread in row order: a stable sort by (charge) particle index
  // fixes the order whatever the split.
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
  const int n = int(x.size());
  const double spring_dt = initial ? 0.0 : dt;
  const int frame_blocks = frame_block_count();
  // What the last requests asked for (Frame::current): nothing of the particles, the balls' blocks only (a coal
  // fill with the tracker on runs faster: docs/benchmark.md, "Observers and frames on demand"), or all.
  const FrameParts in_step = initial ? FrameParts::all : copied_in_step();
  const bool copy = in_step != FrameParts::totals;
  const int copied_blocks = in_step == FrameParts::all ? frame_blocks : std::min(frame_blocks, ball_block_count());
  const int n_engine_blocks = (n + kEngineBlock - 1) / kEngineBlock;
  engine_blocks.resize(size_t(n_engine_blocks));
  thread_out.resize(size_t(std::max(team, 1)));
  // Thread 0's clock at the start of the region and at the end of the owner and the partner pass.
  double t_start = omp_get_wtime(), t_owner = t_start, t_partner = t_start;
#pragma omp parallel num_threads(team) if (team > 1)
  {
    const int tid = omp_get_thread_num();
    const bool clock = tid == 0;
    // The thread's particles (range_begin: about equal work).
    const int lo = range_begin(tid, team), hi = range_begin(tid + 1, team);
    // Owner pass: each particle's row of pairs and its walls. Pair results go to the pair's slots; the
    // touching wall contacts also into the thread's part of the frame's list, in the engine's order.
    ThreadOutput& walls_out = thread_out[size_t(tid)];
    walls_out.list.clear();
    walls_out.overlaps.clear();
    if (!C && vector_kernel) {
      auto& scratch = owner_scratch[size_t(tid)];
      for (int b = lo; b < hi; b += kOwnerBlock) owner_block(b, std::min(hi, b + kOwnerBlock), spring_dt, scratch, walls_out);
    } else {
      for (int i = lo; i < hi; ++i) owner_pass<C>(i, spring_dt, walls_out);
    }
#pragma omp barrier
    if (clock) t_owner = omp_get_wtime();
    // Room in the frame for every thread's wall contacts, made by thread 0 before its partner pass; each thread
    // copies its own list there after the pass (one thread copying all lists, the other waiting, cost time:
    // docs/benchmark.md, "Observers and frames on demand"). On demand only when asked, as the particles.
    if (copy && tid == 0) size_frame_walls();
    // Partner pass: add the pairs each particle is partner in (ascending entry order), gravity, and kick.
    for (int j = lo; j < hi; ++j) partner_pass(j, initial);
#pragma omp barrier
    if (clock) t_partner = omp_get_wtime();
    if (copy) copy_frame_walls(tid);
    // Each block's drum torque, deepest overlap and the frame's totals, by the thread whose range holds the
    // block's first particle (its own lines; the sums of a block in order whatever the thread count).
    for (int b = (lo + kEngineBlock - 1) / kEngineBlock; b * kEngineBlock < hi; ++b) engine_blocks[size_t(b)] = engine_block(b);
    // Collision statistics: the contacts' dissipative work with the velocities the kick just completed.
    if constexpr (C) {
#pragma omp for schedule(static)
      for (int i = 0; i < n; ++i) work_pass(i);
    }
    // The frame in the charge's order, block by block (each thread writes a contiguous range of the frame; a
    // scatter by id made the two threads write the same cache lines once the charge had mixed). Half of what
    // it reads, the other core wrote (its share of a two-thread step: docs/benchmark.md, "Observers and frames
    // on demand"). On demand only when asked.
    if (copy) {
#pragma omp for schedule(static)
      for (int b = 0; b < copied_blocks; ++b) copy_frame_block(b);
    }
  }
  const double t_end = omp_get_wtime();
  // In a fixed order: drum torque and deepest overlap from the blocks. (The frame's wall contacts are the
  // threads' lists one after the other: the threads' ranges follow each other in the engine's order.)
  drum_torque_and_deepest_overlap(initial);
  frame.overlaps.clear();
  for (const ThreadOutput& t : thread_out) frame.overlaps.merge(t.overlaps);  // integer counts: any order, the same sums
  add_up_totals();
  frame.current = !copy ? FrameParts::totals : copied_blocks < frame_blocks ? FrameParts::balls : FrameParts::all;
  if (!initial) {
    phases.owner_s += t_owner - t_start;
    phases.partner_s += t_partner - t_owner;
    phases.gather_s += t_end - t_partner;
    phases.serial_s += omp_get_wtime() - t_end;
  }
}

void DemEngine::Impl::size_frame_walls() {
  std::size_t total = 0;
  for (ThreadOutput& t : thread_out) t.offset = total, total += t.list.size();
  frame.wall_contacts.resize(total);
}

void DemEngine::Impl::copy_frame_walls(int t) {
  const ThreadOutput& tw = thread_out[size_t(t)];
  std::copy(tw.list.begin(), tw.list.end(), frame.wall_contacts.begin() + std::ptrdiff_t(tw.offset));
}

void DemEngine::complete_frame(FrameParts parts) {
  Impl& m = *impl_;
  // The request of this step (the most asked, when asked more than once), after the one of the step before.
  if (m.frame.step != m.asked_step) m.asked_before = m.asked_last, m.asked_last = parts, m.asked_step = m.frame.step;
  m.asked_last = std::max(m.asked_last, parts);
  if (m.frame.current >= parts) return;
  const int team = m.tuner.team(), frame_blocks = m.frame_block_count(), ball_blocks = std::min(frame_blocks, m.ball_block_count());
  // The wall contacts of the last step are still in the lists of the threads that evaluated it.
  if (m.frame.current == FrameParts::totals) {
    m.size_frame_walls();
    for (int t = 0; t < int(m.thread_out.size()); ++t) m.copy_frame_walls(t);
  }
  // The blocks not yet copied: from the first (nothing copied) or after the balls', to the balls' end or all.
  const int first = m.frame.current == FrameParts::totals ? 0 : ball_blocks;
  const int last = parts == FrameParts::all ? frame_blocks : ball_blocks;
#pragma omp parallel for num_threads(team) schedule(static) if (team > 1)
  for (int b = first; b < last; ++b) m.copy_frame_block(b);
  m.frame.current = last == frame_blocks ? FrameParts::all : FrameParts::balls;
}

void DemEngine::step() {
  Impl& m = *impl_;
  const double t0 = m.frame.time_s;
  m.tuner.start_step();
  const std::int64_t builds = m.list_builds;
  // The drum turns at the speed of the step's midpoint (as in the Bullet engine), to the end angle.
  advance_drum(m.frame, m.scene, m.dt);
  m.walls.set_angle(m.frame.drum_angle_rad);
  m.kick_drift();
  m.evaluate(false);
  m.tuner.end_step(m.list_builds != builds);
  ++m.phases.steps;
  m.frame.step += 1;
  m.frame.time_s = t0 + m.dt;
}

}  // namespace millsim
