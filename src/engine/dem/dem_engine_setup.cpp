// DemEngine: construction, the particle order and the Verlet lists, checkpoints and facts (method in
// engine/dem/dem_engine.h, state in engine/dem/dem_engine_impl.h, the passes of a step in dem_engine.cpp).
#include "engine/dem/dem_engine_impl.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/frame_totals.h"
#include "scene/automatic_values.h"
#include "util/error.h"

namespace millsim {
namespace {

std::string num(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

/// The elastic energy of a touching contact of `law` with geometry factor g at overlap delta (m) with its
/// tangential spring xi (m): linear k_n delta^2 / 2, Hertz-Mindlin 2/5 K_n delta^(5/2), plus k_t |xi|^2 / 2 at
/// the overlap's k_t. J
double contact_energy(const ContactLaw& law, double g, double delta, const Eigen::Vector3d& xi) {
  const double kn = law.kn_coeff * g, kt = law.kt_coeff * g;
  if (law.force_law == DemForceLaw::HertzMindlin) {
    const double s = std::sqrt(delta);
    return 0.4 * kn * delta * delta * s + 0.5 * kt * s * xi.squaredNorm();
  }
  return 0.5 * kn * delta * delta + 0.5 * kt * xi.squaredNorm();
}

}  // namespace

double DemEngine::max_stable_dt(const Scene& s, const Charge& c) { return dem_stable_dt_s(s.engine.dem, make_contact_table(s, c).shortest_duration_s); }

double DemEngine::checked_dt(const Scene& s, const Charge& c, std::string* rule) {
  const DemSettings& d = s.engine.dem;
  const ContactTable table = make_contact_table(s, c);
  // Time step: the scene's if stable, otherwise refused; 0 = the stable step.
  const double dt_max = dem_stable_dt_s(d, table.shortest_duration_s);
  const std::string limit = "engine.dem.dt_fraction (" + num(d.dt_fraction) + ") x the shortest contact duration (" + num(table.shortest_duration_s) +
                            " s, " + pair_type_name(table.shortest_pair) + " contact of the lightest particles at " + num(table.impact_speed_m_s) +
                            " m/s, overlapping " + num(table.shortest_peak_overlap_rel) + " of the smaller radius) = " + num(dt_max) + " s";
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
  threads = dem_threads(d, omp_get_max_threads());
  // Tiny charges run on one thread (a fork costs more than the work); otherwise the tuner picks per step.
  tuner = TeamTuner(c.particles.size() >= 256 ? threads : 1, d.thread_policy == ThreadPolicy::Adaptive);

  // Particles, first in the charge's order.
  frame.props = make_props(c);
  const ParticleProps& P = *frame.props;
  const int n = int(P.size());
  id.resize(n);
  for (int i = 0; i < n; ++i) id[i] = i;
  at = id;
  load_constants();
  double r_min = n ? radius[0] : 0.01, r_max = r_min;
  for (int i = 0; i < n; ++i) {
    r_min = std::min(r_min, radius[i]);
    r_max = std::max(r_max, radius[i]);
  }
  x.resize(n);
  v.resize(n);
  w.resize(n);
  for (int i = 0; i < n; ++i) {
    x[i] = c.particles[i].position_m;
    v[i] = c.particles[i].velocity_m_s;
    w[i] = c.particles[i].omega_rad_s;
  }
  frame.position_m = x;
  frame.velocity_m_s = v;
  frame.omega_rad_s = w;
  contacts.assign(n, 0);
  ball_wall_contacts.assign(n, 0);
  frame.contacts.assign(n, 0);
  frame.ball_wall_contacts.assign(n, 0);
  start_frame_clock(frame, s, c);
  frame.dt_s = dt;
  force.assign(n, Vec::Zero());
  torque.assign(n, Vec::Zero());
  v_pred = v;
  w_pred = w;
  own_force.resize(n);
  own_torque.resize(n);
  own_contacts.resize(n);
  own_ball_wall.resize(n);
  wall_torque_x.resize(n);
  overlap_rel.resize(n);
  overlap_m.resize(n);
  vector_kernel = dem_vector_kernel(d, dem_detail::pair_kernel_available());
  hertz = table.law[0].force_law == DemForceLaw::HertzMindlin;
  owner_scratch.resize(size_t(std::max(threads, 1)));
  fields = s.outputs.particle_forces;
  if (fields) {
    for (auto* a : {&own_normal, &own_lever_fn, &contact_force_N, &normal_force_N, &pressure_Pa}) a->assign(n, 0.0);
    for (auto* a : {&frame.contact_force_N, &frame.normal_force_N, &frame.pressure_Pa}) a->assign(n, 0.0);
  }
  collect = s.outputs.collision_spectrum;
  frame.collisions.recorded = collect;
  // Under Hertz-Mindlin the tangential spring's stiffness changes with the overlap, so its energy is no
  // potential and the split of the dissipation per contact is not measured (docs/collision_spectrum.md).
  frame.collisions.dissipation_split = collect && !hertz;
  if (collect) {
    thread_impacts.resize(size_t(std::max(threads, 1)));
    own_dissipated.assign(n, {});
  }

  // Lists: the skin of engine.dem.skin_m (automatic: dem_skin_m). The grid covers the drum with its staves.
  skin = dem_skin_m(d, r_min, r_max);
  const double E = geo.shell_corner_radius_m() + geo.stave_thickness_m;
  pairs = NeighborList(radius, skin, Vec(-geo.half_length_m, -E, -E), Vec(geo.half_length_m, E, E));
  walls = DemWalls(geo, r_max + skin);
  walls.set_angle(frame.drum_angle_rad);
  rebuild();
  evaluate(true);
}

void DemEngine::Impl::load_constants() {
  const ParticleProps& P = *frame.props;
  const size_t n = id.size();
  for (auto* a : {&radius, &inv_radius, &mass, &inv_mass, &inertia, &inv_inertia, &damp_shell, &damp_end}) a->resize(n);
  for (auto* a : {&species, &shell_law, &end_law}) a->resize(n);
  for (size_t i = 0; i < n; ++i) {
    const size_t c = size_t(id[i]);
    radius[i] = P.radius_m[c];
    mass[i] = P.mass_kg[c];
    inertia[i] = P.inertia_kg_m2[c];
    inv_mass[i] = 1 / mass[i];
    inv_inertia[i] = 1 / inertia[i];
    inv_radius[i] = 1 / radius[i];
    species[i] = static_cast<std::uint8_t>(P.species[c]);
    shell_law[i] = static_cast<std::uint8_t>(wall_pair(P.species[c], WallKind::Shell));
    end_law[i] = static_cast<std::uint8_t>(wall_pair(P.species[c], WallKind::EndWall));
    const ContactLaw& ls = table[wall_pair(P.species[c], WallKind::Shell)];
    const ContactLaw& le = table[wall_pair(P.species[c], WallKind::EndWall)];
    damp_shell[i] = ls.damping(mass[i], ls.kn_coeff * ls.wall_geometry(radius[i]));
    damp_end[i] = le.damping(mass[i], le.kn_coeff * le.wall_geometry(radius[i]));
  }
}

void DemEngine::Impl::renumber(const std::vector<std::int32_t>& order) {
  const size_t n = order.size();
  auto permute = [&](auto& a) {
    std::remove_reference_t<decltype(a)> b(n);
    for (size_t i = 0; i < n; ++i) b[i] = a[size_t(order[i])];
    a.swap(b);
  };
  permute(id);
  for (size_t i = 0; i < n; ++i) at[size_t(id[i])] = std::int32_t(i);
  for (auto* a : {&x, &v, &w, &v_pred, &w_pred, &force, &torque}) permute(*a);
  permute(contacts);  // the owner pass reads the last step's counts (rolling_inertia)
  permute(ball_wall_contacts);
  load_constants();
  pairs.renumber(order);
}

void DemEngine::Impl::rebuild() {
  // Cell order every kRenumberEvery builds: the particles' data then sit in memory as they sit in space
  // (cache lines and each thread's range). Without it the order decays as the charge mixes, and a mixed
  // charge runs slower, the more so on more threads (docs/dem.md, "particle order").
  if (list_builds++ % kRenumberEvery != 0) return build_lists(nullptr);
  const std::vector<std::int32_t> order = pairs.cell_order(x);
  renumber(order);
  build_lists(&order);
}

void DemEngine::Impl::build_lists(const std::vector<std::int32_t>* prev_row) {
  const int team = tuner.team();
  const int n = int(x.size());
  x_ref = x;
  phi_ref = frame.drum_angle_rad;
  // Pairs: carry springs and touching flags over to the new entries; damping per pair from m*.
  pairs.build(x, id, prev_row, team);
  {
    const auto& prev = pairs.previous_entry();
    const std::int32_t m = std::int32_t(pairs.size());
    std::vector<PairSlot> s2(m);
    std::vector<std::uint8_t> t2(m);
    out.resize(size_t(m));
    if (fields) pair_field.resize(size_t(m));
#pragma omp parallel for num_threads(team) schedule(static, 64) if (team > 1)
    for (int i = 0; i < n; ++i) {
      // No pair has touched yet at this build's entries: the owner pass sets each touching one's record.
      for (std::int32_t q = pairs.incident_begin(i); q < pairs.incident_end(i); ++q) out[size_t(q)].touching = 0;
      for (std::int32_t k = pairs.row_begin(i); k < pairs.row_end(i); ++k) {
        const std::int32_t p = prev[k];
        const int j = pairs.partner(k);
        if (p >= 0) {
          s2[k] = slot[p];
          t2[k] = touching[p];
        } else {
          const double m_eff = mass[i] * mass[j] / (mass[i] + mass[j]);
          const ContactLaw& law = table.law[species[i] + species[j]];
          s2[k] = PairSlot{Vec::Zero(), law.damping(m_eff, law.kn_coeff * law.pair_geometry(radius[i], radius[j]))};
          t2[k] = 0;
        }
      }
    }
    slot.swap(s2);
    touching.swap(t2);
  }
  // Walls likewise.
  wall_list.build(walls, x, radius, skin, prev_row, team);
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
  }
  size_work_slots();
  update_work_split();
}

void DemEngine::Impl::update_work_split() {
  const int n = int(x.size());
  work_prefix.assign(size_t(n) + 1, 0);
  for (int i = 0; i < n; ++i) {
    std::int64_t touching_pairs = 0;
    for (std::int32_t k = pairs.row_begin(i); k < pairs.row_end(i); ++k) touching_pairs += touching[k];
    const std::int64_t cost = kWorkParticle + (pairs.row_end(i) - pairs.row_begin(i)) + (pairs.incident_end(i) - pairs.incident_begin(i)) +
                              kWorkTouching * touching_pairs + kWorkWall * (wall_list.row_end(i) - wall_list.row_begin(i));
    work_prefix[size_t(i) + 1] = work_prefix[size_t(i)] + cost;
  }
}

int DemEngine::Impl::range_begin(int t, int team) const {
  const int n = int(x.size());
  if (t <= 0) return 0;
  if (t >= team) return n;
  const std::int64_t goal = work_prefix.back() * t / team;
  return int(std::lower_bound(work_prefix.begin(), work_prefix.end(), goal) - work_prefix.begin());
}

void DemEngine::Impl::size_work_slots() {
  if (!collect) return;
  pair_work.resize(pairs.size());
  wall_work.resize(wall_list.size());
}

double DemEngine::Impl::elastic_energy() const {
  double e = 0;
  for (int i = 0; i < int(x.size()); ++i) {
    for (std::int32_t k = pairs.row_begin(i); k < pairs.row_end(i); ++k) {
      const int j = pairs.partner(k);
      const double overlap = radius[i] + radius[j] - (x[i] - x[j]).norm();
      if (overlap <= 0) continue;
      e += contact_energy(table.law[species[i] + species[j]], table.law[species[i] + species[j]].pair_geometry(radius[i], radius[j]), overlap,
                          slot[k].spring);
    }
    WallHit hit;
    for (std::int32_t k = wall_list.row_begin(i); k < wall_list.row_end(i); ++k) {
      const int wall = wall_list.wall(k);
      if (!walls.touch(wall, x[i], radius[i], hit)) continue;
      const ContactLaw& law = table[wall_pair(Species(species[i]), walls.kind(wall))];
      e += contact_energy(law, law.wall_geometry(radius[i]), hit.overlap_m, wall_spring[k]);
    }
  }
  return e;
}

DemEngine::DemEngine(const Scene& s, const Charge& c) : impl_(std::make_unique<Impl>(s, c)) {}
DemEngine::~DemEngine() = default;

void DemEngine::save_state(StateWriter& w) const {
  const Impl& m = *impl_;
  w.put("dem.particles", std::uint64_t(m.frame.size()));
  save_frame(w, m.frame);
  w.put("dem.order", m.id);
  w.put("dem.list_builds", m.list_builds);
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
  // The engine's order of the particles at the save: a permutation of the charge's indices.
  std::vector<std::int32_t> saved;
  r.get("dem.order", saved, n);
  std::vector<std::int32_t> order(static_cast<size_t>(n));
  std::vector<char> seen(static_cast<size_t>(n), 0);
  for (long long i = 0; i < n; ++i) {
    const std::int32_t c = saved[size_t(i)];
    if (c < 0 || c >= n || seen[size_t(c)]) r.fail("dem.order", "not a permutation of the charge's particle indices");
    seen[size_t(c)] = 1;
    order[size_t(i)] = m.at[size_t(c)];
  }
  m.renumber(order);
  for (long long i = 0; i < n; ++i) {
    const size_t c = size_t(m.id[size_t(i)]);
    m.x[size_t(i)] = m.frame.position_m[c];
    m.v[size_t(i)] = m.frame.velocity_m_s[c];
    m.w[size_t(i)] = m.frame.omega_rad_s[c];
    m.contacts[size_t(i)] = m.frame.contacts[c];
    m.ball_wall_contacts[size_t(i)] = m.frame.ball_wall_contacts[c];
  }
  // The totals as the steps sum them: the engine's blocks in order.
  m.engine_blocks.resize((size_t(n) + Impl::kEngineBlock - 1) / Impl::kEngineBlock);
  for (size_t b = 0; b < m.engine_blocks.size(); ++b) m.engine_blocks[b].totals = m.engine_totals(int(b));
  m.add_up_totals();
  m.frame.current = FrameParts::all;
  r.get("dem.list_builds", m.list_builds);
  r.get("dem.force_N", m.force, n);
  r.get("dem.torque_Nm", m.torque, n);
  r.get("dem.x_ref_m", m.x_ref, n);
  r.get("dem.phi_ref_rad", m.phi_ref);
  // The lists as they were built: from the build's positions with the walls at the build's angle. The
  // build is a function of those and the order alone, so the entries come in the saved order.
  m.walls.set_angle(m.phi_ref);
  const int team = m.tuner.team();
  m.pairs.build(m.x_ref, m.id, nullptr, team);
  m.wall_list.build(m.walls, m.x_ref, m.radius, m.skin, nullptr, team);
  r.get("dem.pair_slots", m.slot, (long long)m.pairs.size());
  r.get("dem.pair_touching", m.touching, (long long)m.pairs.size());
  r.get("dem.wall_springs_m", m.wall_spring, (long long)m.wall_list.size());
  r.get("dem.wall_touching", m.wall_touching, (long long)m.wall_list.size());
  r.get("dem.drum_torque_prev_Nm", m.drum_torque_prev);
  m.out.assign(m.pairs.size(), dem_detail::PairOut{});
  if (m.fields) m.pair_field.assign(m.pairs.size(), dem_detail::PairFieldRecord{});
  m.update_work_split();
  m.size_work_slots();
  m.walls.set_angle(m.frame.drum_angle_rad);
}

const Frame& DemEngine::frame() const { return impl_->frame; }
const ContactTable& DemEngine::contact_table() const { return impl_->table; }
double DemEngine::elastic_energy_J() const { return impl_->elastic_energy(); }
long DemEngine::list_builds() const { return long(impl_->list_builds); }
const DemPhaseTimes& DemEngine::phase_times() const { return impl_->phases; }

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
  const char* unit = m.hertz ? " N/m^1.5" : " N/m";
  std::ostringstream o;
  o << (m.hertz ? "Hertz-Mindlin" : "linear spring-dashpot") << ", no attraction; " << m.table.stiffness_rule
    << "; k_n of mean-mass partners ball_ball=" << num(bb.ref_kn) << unit << " ball_wall=" << num(bw.ref_kn) << unit;
  if (!m.hertz) o << "; tangential_ratio=" << d.tangential_ratio;
  o << "; damping factor ball_ball=" << num(bb.damping_factor) << " ball_wall=" << num(bw.damping_factor) << "; dt_fraction=" << d.dt_fraction
    << " skin_m=" << num(m.skin) << " threads=" << m.threads << " thread_policy=" << enum_name(d.thread_policy) << " kernel=" << (m.vector_kernel ? "avx2" : "scalar");
  i.settings = o.str();
  return i;
}

}  // namespace millsim
