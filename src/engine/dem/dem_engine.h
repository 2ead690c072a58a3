// DemEngine: the spring-dashpot DEM engine (Cundall-Strack, as the paper's PFC3D). Force law and its
// parameterisation in engine/dem/dem_contact_model.h, the drum's walls in engine/dem/dem_walls.h, the pair search in
// engine/dem/neighbor_list.h.
//
// Integration: velocity Verlet (second order) with predicted velocities for the dashpots:
//   v+ = v + dt/2 a,  w+ = w + dt/2 alpha,  x <- x + dt v+               (kick, drift)
//   forces at the new positions; springs advance with v+, dashpots use the predicted v+ + dt/2 a
//   v <- v+ + dt/2 a_new,  w <- w+ + dt/2 alpha_new                       (kick)
// The predictor makes the velocity-dependent forces second order too, and a contact's first step is
// weighted by when in the step it began (see contact_force), so restitution and duration converge as dt^2.
// The drum turns at the speed of the step's midpoint, to the step's end angle before the forces.
//
// Parallel and deterministic: each pair is evaluated once, in its owner's row, into per-pair slots; then
// every particle sums its own row, its walls and the pairs it is partner in, each in a fixed order. No
// sum depends on how the work is split, so the state is bit-identical for any number of threads.
//
// Frame semantics as the Bullet engine: drum_torque_Nm is the x component of sum (p x F_on_drum) plus the
// rolling couples on the drum, averaged over the step as the leapfrog applies it (the mean of the start and
// end evaluations, so that drum torque = gravity torque - dL/dt holds to round-off); wall_contacts carry
// the end-of-step forces times dt on the particle; contacts counts overlapping neighbours and walls.
#pragma once

#include <memory>
#include <string>

#include "engine/dem/dem_contact_model.h"
#include "engine/engine.h"

namespace millsim {

/// Where the steps' wall time has gone, part by part, as thread 0 saw it (a part of a parallel pass ends at
/// its closing barrier, so a wait for the slower thread counts in the part it ends). For `millsim bench`:
/// the parts that do not shrink with more threads, or grow, are the ones to work on. Steps only, not the
/// evaluation at construction. s
struct DemPhaseTimes {
  double drift_s = 0;    ///< half kick, drift and the list check
  double rebuild_s = 0;  ///< list builds, with the renumbering in cell order
  double owner_s = 0;    ///< owner pass: every pair's and wall contact's force (and the frame's wall contacts), from the start of the force region
  double partner_s = 0;  ///< partner pass: each particle's sums and the second half kick
  double gather_s = 0;   ///< drum torque, deepest overlap and the frame's totals per block, work pass (collision statistics only), the copy into the frame (not on demand), to the region's end
  double serial_s = 0;   ///< adding up the blocks and the threads' wall contacts, on one thread
  long steps = 0;
  /// All parts. s
  double total_s() const { return drift_s + rebuild_s + owner_s + partner_s + gather_s + serial_s; }
};

class DemEngine final : public Engine {
 public:
  /// Throws InputError when engine.dt_s exceeds max_stable_dt() (unless engine.dem.allow_unstable_dt).
  DemEngine(const Scene& scene, const Charge& charge);
  ~DemEngine() override;
  void step() override;
  const Frame& frame() const override;
  EngineInfo info() const override;
  /// A step copies into the frame, in its parallel region, the parts that the requests after each of the two
  /// steps before it both asked for (so the tracker's every-step balls are copied in passing, and a profile's
  /// tick does not make the next step copy the coal); complete_frame copies the rest when asked. The totals
  /// are summed in the engine's order either way, so they do not depend on it.
  void complete_frame(FrameParts parts) override;
  /// Checkpoints carry the frame, the last forces, the tangential springs of every listed pair and wall
  /// contact, and the positions and drum angle of the last list build, from which the lists are rebuilt
  /// entry for entry: a resumed run continues bit for bit.
  bool checkpointable() const override { return true; }
  void save_state(StateWriter& w) const override;
  void restore_state(StateReader& r) override;

  /// Largest time step a scene may set, and the automatic one: dem_stable_dt_s (scene/automatic_values.h)
  /// of the shortest contact duration of any pair the charge can form. s
  static double max_stable_dt(const Scene& scene, const Charge& charge);
  /// The time step the engine would run with and the rule behind it; throws InputError (naming
  /// engine.dt_s and the largest allowed value) when the scene's step is above the stable limit. Callers
  /// outside the engine layer use check_engine (engine/engine.h).
  static double checked_dt(const Scene& scene, const Charge& charge, std::string* rule = nullptr);
  /// The contact laws in use.
  const ContactTable& contact_table() const;
  /// Energy stored in the normal and tangential springs of all overlapping contacts now. J
  double elastic_energy_J() const;
  /// Neighbour-list builds so far.
  long list_builds() const;
  /// Wall time per part of the steps so far.
  const DemPhaseTimes& phase_times() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace millsim
