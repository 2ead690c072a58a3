// DemEngine::Impl: the state of the spring-dashpot DEM engine, shared by its two sources, dem_engine.cpp
// (the passes of a step) and dem_engine_setup.cpp (construction, the particle order and the lists,
// checkpoints). Private to the engine (engine/dem/dem_engine.h has the method); include it first, before Eigen.
#pragma once

// Eigen vectorises a Vector3d as one packet of 2 and a scalar; here that costs more than it saves (the
// contact kernel ran faster as plain scalar code).
#define EIGEN_UNALIGNED_VECTORIZE 0
#include <omp.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/dem/dem_engine.h"
#include "engine/dem/dem_pair_kernel.h"
#include "engine/dem/dem_walls.h"
#include "engine/frame_totals.h"
#include "engine/drum_geometry.h"
#include "engine/dem/neighbor_list.h"
#include "engine/team_tuner.h"

namespace millsim {
namespace dem_detail {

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
/// What the owner pass leaves for the partner of a pair, at the entry's place in the partner's incidence
/// row (NeighborList::incident_position): the partner pass then reads its row's records one after the other.
/// Indexed by entry, each was a cache miss (the records of 3 000 balls' entries outgrow the L2), a large
/// part of the partner pass's time (docs/dem.md, "threads").
struct PairOut {
  Vec force;                   ///< force on the partner is minus this. N
  Vec torque;                  ///< torque on the partner. N m
  std::uint8_t owner_is_ball;  ///< the owner is a ball (for the partner's ball_wall_contacts)
  std::uint8_t touching;       ///< the pair touched at this evaluation (0: force and torque are stale)
};
/// What one particle's own contacts (its row of pairs, its walls) add up to in the owner pass.
struct RowSum {
  Vec force = Vec::Zero(), torque = Vec::Zero();  // on the particle. N, N m
  int contacts = 0, heavy = 0;                    // contacts; of them with balls and walls
  double overlap_rel = 0, overlap_m = 0;          // deepest overlap: of the smaller radius, 1; and m
  double drum_torque_x = 0;                       // x torque of its wall contacts on the drum. N m
  // With the particle fields (outputs.particle_forces) only:
  double normal_N = 0;     // sum of its contacts' normal force magnitudes. N
  double lever_fn_Nm = 0;  // sum of -l.F over its contacts (l: centre to contact point; 3 V x the mean stress). N m
};
/// What the owner pass leaves for the partner's particle fields, beside PairOut (outputs.particle_forces only).
struct PairFieldRecord {
  double normal_N;     ///< normal force magnitude. N
  double lever_fn_Nm;  ///< -l.F of the partner's side: its lever times the normal force. N m
};
/// What a thread's owner pass leaves for the frame: its touching wall contacts, its range in order, as the
/// owner pass evaluates them (a pass of its own over every listed wall cost time of its own: docs/benchmark.md,
/// "Observers and frames on demand"), and the depths of its contacts. A cache line each: the lists' ends move with every
/// contact, on both threads at once.
struct alignas(64) ThreadOutput {
  std::vector<WallContact> list;
  std::size_t offset = 0;     // where the list goes in the frame's (the lists of the threads before it)
  OverlapHistogram overlaps;  // the thread's touching contacts by pair type and depth
};
/// A thread's room for the owner pass of a block of particles through the vector kernels.
struct alignas(64) OwnerScratch {  // a cache line of its own: each thread resizes its vectors as it goes
  ContactBatch pair{kPairFieldCount};            // the block's touching pairs
  ContactBatch wall{kWallFieldCount};            // and wall contacts
  std::vector<std::int32_t> entry, owner;        // each touching pair's list entry and owner
  std::vector<std::int32_t> wall_entry, wall_owner;  // the same for wall contacts (entries of the wall list)
  std::vector<WallHit> hit;                      // where each wall contact touches
  std::vector<RowSum> rows;                      // each owner's sums
};

}  // namespace dem_detail

struct DemEngine::Impl {
  using Vec = dem_detail::Vec;
  using PairSlot = dem_detail::PairSlot;
  using PairWork = dem_detail::PairWork;
  using WallWork = dem_detail::WallWork;
  using PairOut = dem_detail::PairOut;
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

  // Particles, in the engine's order: renumbered in cell order every kRenumberEvery list builds, so that
  // neighbours in space sit next to each other in memory (and in one thread's range); id[i] is the charge
  // index of the particle at i. The frame holds the charge's order: the last loop of evaluate_passes gathers
  // into it after each step. Springs,
  // owners and sums follow the charge index (NeighborList keys), so the physics does not depend on the
  // thread count; the renumbering changes only the order of sums.
  std::vector<std::int32_t> id, at;  // charge index of engine particle i; engine index of charge particle c
  static constexpr std::int64_t kRenumberEvery = 16;  // list builds per renumbering (~every 200 steps)
  std::int64_t list_builds = 0;  // list builds so far (renumbered before those with list_builds % kRenumberEvery == 0)
  std::vector<Vec> x, v, w;  // centres (m), velocities (m/s; half-step values during a step), spins (rad/s)
  std::vector<std::uint16_t> contacts, ball_wall_contacts;  // as the frame's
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
  // The particle fields (outputs.particle_forces; docs/particle_fields.md): the owner pass's sums, each pair's
  // record for its partner (by incidence place, as out), and each particle's fields after the partner pass.
  bool fields = false;
  std::vector<double> own_normal, own_lever_fn;                 // N, N m
  std::vector<dem_detail::PairFieldRecord> pair_field;               // by place in the partners' incidence rows
  std::vector<double> contact_force_N, normal_force_N, pressure_Pa;  // as the frame's. N, N, Pa

  // Pairs: list, and per entry the carried state, touching flag and the owner pass's output.
  NeighborList pairs;
  std::vector<PairSlot> slot;
  std::vector<std::uint8_t> touching;
  std::vector<PairOut> out;  // by place in the partners' incidence rows; all zero after each list build
  // Walls: list, and per entry the spring and the touching flag (what a touching contact did goes into the
  // frame's list as the owner pass evaluates it).
  DemWalls walls;
  WallList wall_list;
  std::vector<Vec> wall_spring;
  std::vector<std::uint8_t> wall_touching;

  // The owner pass through the vector kernels (engine.dem.kernel "auto" where pair_kernel_available(); not
  // with collision statistics): blocks of kOwnerBlock owners, a scratch per thread.
  bool vector_kernel = false;
  bool hertz = false;  // the Hertz-Mindlin law (engine.dem.contact_law): the kernels scale k_n, k_t and c_n with the overlap
  static constexpr int kOwnerBlock = 64;
  std::vector<dem_detail::OwnerScratch> owner_scratch;

  // Each thread's particles: a contiguous range, of about equal work rather than equal count (in cell order
  // the lower half of a drum holds the bed and most contacts: split by count, the first of two threads took
  // much longer than the second in the owner pass). work_prefix[i]: the estimated work of
  // particles [0, i), in units of about one listed entry checked: kWorkParticle per particle, one per pair
  // entry it owns or is partner in, kWorkTouching more per touching pair it owns, kWorkWall per listed wall.
  // kWorkTouching was chosen from both threads' owner and partner pass times on the paper slice with 6, 14,
  // 24 and 32 (the times: docs/benchmark.md, "The DEM: threads and the adaptive team"; the imbalance by count: docs/dem.md,
  // "threads"). Set at every list build; the split changes no result (no sum depends on it).
  std::vector<std::int64_t> work_prefix;
  static constexpr std::int64_t kWorkParticle = 8, kWorkTouching = 24, kWorkWall = 3;
  void update_work_split();
  /// First particle of thread t of a team of `team` (t = team: the particle count).
  int range_begin(int t, int team) const;


  double drum_torque_prev = 0;  // x torque on the drum at the last evaluation. N m
  DemPhaseTimes phases;         // wall time of the steps' parts (thread 0's clock, omp_get_wtime)

  // Collision statistics (outputs.collision_spectrum): per-thread impact lists, merged in particle order,
  // and per-particle dissipation per pair type, summed in index order (no sum depends on the threads).
  bool collect = false;
  std::vector<std::vector<Impact>> thread_impacts;
  std::vector<std::array<double, kPairTypeCount>> own_dissipated;  // J
  std::vector<PairWork> pair_work;                                 // per pair entry
  std::vector<WallWork> wall_work;                                 // per wall entry

  Impl(const Scene& s, const Charge& c);
  /// The per-particle constants (radius, mass, laws, damping) in the order `id`, from the frame's props.
  void load_constants();
  /// Renumbers the particles in the order `order` (old indices): id, the dynamic state and the constants.
  void renumber(const std::vector<std::int32_t>& order);
  /// Renumbers the particles in cell order and rebuilds both lists, carrying the contact history over.
  void rebuild();
  /// Builds both lists at the current positions; prev_row as in NeighborList::build.
  void build_lists(const std::vector<std::int32_t>* prev_row);
  /// Forces at the current positions, the partner pass's half kick (not when `initial`), the frame's
  /// contacts, drum torque, deepest overlap and wall contacts.
  void evaluate(bool initial);
  template <bool C>
  void evaluate_passes(bool initial);
  using RowSum = dem_detail::RowSum;
  /// What one particle's own contacts add to the collision statistics (C = true only).
  struct RowCollect {
    std::array<double, kPairTypeCount> dissipated{};  // J
    std::vector<Impact>* impacts = nullptr;           // the thread's list
  };
  /// The owner pass of particle i: its row of pairs (pair_row, results into the pair slots) and its walls
  /// (wall_row), summed into its own_* entries. The spring advances by spring_dt (s). Its touching wall
  /// contacts are appended to out.list (the thread's part of the frame's list), every touching contact's depth
  /// to out.overlaps. C: also the
  /// collision statistics (impacts into the thread's list, dissipation into own_dissipated).
  template <bool C>
  void owner_pass(int i, double spring_dt, dem_detail::ThreadOutput& out);
  /// The owner pass of particles [i0, i1) through pair_kernel and wall_kernel, bit for bit owner_pass<false>
  /// of each: the block's listed pairs and walls are checked, the touching ones evaluated four at a time, then
  /// each owner's row and walls summed in order.
  void owner_block(int i0, int i1, double spring_dt, dem_detail::OwnerScratch& s, dem_detail::ThreadOutput& out);
  /// owner_block's steps: the scratch sized for a block's pair_entries and wall_entries; the listed pairs
  /// [k0, k1) and walls [m0, m1) checked, the touching ones' entries into s (returned: how many), the separated
  /// ones' springs dropped; the touching ones' inputs into the batches; each owner of [i0, i1) summed from
  /// the evaluated batches (c pairs, cw wall contacts) and stored.
  void size_owner_scratch(int pair_entries, int wall_entries, dem_detail::OwnerScratch& s);
  int check_block_pairs(std::int32_t k0, std::int32_t k1, dem_detail::OwnerScratch& s);
  int check_block_walls(std::int32_t m0, std::int32_t m1, dem_detail::OwnerScratch& s);
  void gather_block_pairs(int c, dem_detail::OwnerScratch& s);
  void gather_block_walls(int cw, dem_detail::OwnerScratch& s);
  void sum_block(int i0, int i1, int c, int cw, dem_detail::OwnerScratch& s, dem_detail::ThreadOutput& out);
  /// Particle j's fields after the partner pass (outputs.particle_forces): its own sums, its partners' records and
  /// the sum of its contact forces. N
  void partner_fields(int j, const Vec& contact_force);
  /// Stores particle i's owner-pass sums.
  void store_own(int i, const RowSum& r);
  /// A touching pair k of owner i, evaluated: its results into the pair's slot and into i's sums r.
  /// torque_i, torque_j: on the owner and on the partner; its depth into `overlaps`. N, N m, m
  void add_pair(RowSum& r, int i, std::int32_t k, const Vec& force, const Vec& torque_i, const Vec& torque_j, double overlap_m,
                OverlapHistogram& overlaps);
  /// The particle fields of touching pair k of owner i (fn: normal force, li, lj: the levers of owner and partner): into
  /// i's sums r and the partner's record. N, m
  void add_pair_field(RowSum& r, std::int32_t k, double fn, double li, double lj);
  /// Listed pair k stopped touching: its flags cleared (entry and partner record) and its spring lost.
  void drop_pair(std::int32_t k);
  /// A touching wall contact k of particle i, evaluated: its results into the entry and into i's sums r
  /// (with the drum torque), its record (impulses = these forces times dt) onto out.list and its depth into
  /// out.overlaps. N, N, N m, N
  void add_wall(RowSum& r, int i, std::int32_t k, const WallHit& hit, const Vec& force, const Vec& tangential, const Vec& rolling,
                double normal_N, dem_detail::ThreadOutput& out);
  /// Kinematics of particle i against the wall point of `hit` (turning with the drum), with the lever from
  /// i's centre to that point (m) and the point's velocity (m/s).
  struct WallKinematics {
    ContactKinematics kin;
    Vec arm, wall_velocity;
  };
  WallKinematics wall_kinematics(int i, const WallHit& hit) const;
  /// The moment of inertia a contact's rolling resistance may stop in one step: particle i's, shared among its
  /// contacts of the last step (each contact caps its rolling torque at what stops the relative rolling in a
  /// step on its own; a ball on two or three narrow facets took two or three times that, and the lock of a
  /// 1 m lever gained energy). kg m^2
  double rolling_inertia(int i) const { return inertia[i] / double(contacts[i] > 1 ? contacts[i] : 1); }
  /// I_i I_j / (I_i + I_j) of the two shares. kg m^2
  double rolling_inertia(int i, int j) const {
    const double a = rolling_inertia(i), b = rolling_inertia(j);
    return a * b / (a + b);
  }
  /// Pair type and normal damping (N s/m) of particle i's contacts with a wall of this kind.
  int wall_type(int i, WallKind kind) const { return kind == WallKind::Shell ? shell_law[i] : end_law[i]; }
  double wall_damping(int i, WallKind kind) const { return kind == WallKind::Shell ? damp_shell[i] : damp_end[i]; }
  /// pair_row sums particle i's row of pairs from zero; wall_row adds its walls to the pairs' sums r. The
  /// sums travel by value (not as references into the engine) so that they can stay in registers.
  template <bool C>
  RowSum pair_row(int i, double spring_dt, RowCollect* c, OverlapHistogram& overlaps);
  template <bool C>
  RowSum wall_row(int i, double spring_dt, RowSum r, RowCollect* c, dem_detail::ThreadOutput& out);
  /// The work pass of particle i (collision statistics, after the last half kick): the dissipative forces of
  /// its own contacts against the end-of-step velocities, added to own_dissipated[i].
  void work_pass(int i);
  /// The step's impacts in particle order and its dissipation per pair type, into the frame.
  void gather_collisions();
  /// Sizes the work slots to the lists (collision statistics only).
  void size_work_slots();
  /// The partner pass of particle j: its own sums, the pairs it is partner in, gravity; then the half kick.
  void partner_pass(int j, bool initial);
  /// One block of kEngineBlock particles (engine order): the x torque of its wall contacts on the drum (N m,
  /// summed in order) and its deepest overlap (the first particle of it; its index in the engine's order).
  struct EngineBlock {
    double torque_x = 0, overlap_rel = 0, overlap_m = 0;
    int particle = -1;
    FrameTotals totals;  // the frame's totals over the block (engine_totals)
  };
  static constexpr int kEngineBlock = 256;
  std::vector<EngineBlock> engine_blocks;
  using ThreadOutput = dem_detail::ThreadOutput;
  std::vector<ThreadOutput> thread_out;
  /// Sizes frame.wall_contacts to the threads' lists and sets their offsets; copies thread t's list there.
  void size_frame_walls();
  void copy_frame_walls(int t);
  EngineBlock engine_block(int b) const;
  /// The frame's totals over engine block b, in the engine's order (through add_particle, as frame_totals
  /// sums a frame's blocks in the charge's order). Each block is summed by the thread whose range holds its
  /// first particle, from that thread's own lines, and the blocks are added up in order: the totals do not
  /// depend on the thread count, and need no copy of the frame.
  FrameTotals engine_totals(int b) const;
  /// frame.totals from engine_blocks, in order.
  void add_up_totals();
  /// The parts asked for (DemEngine::complete_frame) after the last step and the one before it (the most asked
  /// on each), and the step of the last request; a step copies the lesser of the two in passing.
  FrameParts asked_last = FrameParts::all, asked_before = FrameParts::all;
  std::int64_t asked_step = -1;
  /// What a step copies in passing: the lesser of the last two steps' requests.
  FrameParts copied_in_step() const { return std::min(asked_last, asked_before); }
  /// Frame blocks that hold a ball (the balls come first in the charge's order).
  int ball_block_count() const { return int((size_t(frame.props->balls) + kFrameTotalsBlock - 1) / kFrameTotalsBlock); }
  /// Blocks of kFrameTotalsBlock charges in the frame (the last may be part of one).
  int frame_block_count() const { return int((x.size() + kFrameTotalsBlock - 1) / kFrameTotalsBlock); }
  /// The frame's per-particle arrays from the engine's, in the charge's order, for the charges of block b.
  void copy_frame_block(int b);
  /// Drum torque (averaged over the step unless `initial`) and the deepest overlap, from the blocks in order
  /// (so that neither depends on the thread count).
  void drum_torque_and_deepest_overlap(bool initial);
  void kick_drift();
  double elastic_energy() const;
};

}  // namespace millsim
