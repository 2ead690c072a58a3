// LiggghtsReplay: an Engine that replays a finished LIGGGHTS case (liggghts_case.h) from its dumps, so
// that `millsim analyse liggghts` runs the same observers as `millsim run`. Each step is the next dump:
// dt = the dump interval. The drum torque of a frame is LIGGGHTS' mean over the interval that ends at
// the dump (torque.txt); the drum angle and speed follow the scene's spin-up ramp, as the case drives
// its meshes. Contacts are not in the dumps: a frame's contacts are the overlaps of its positions with
// each other and with the drum (millsim's own drum geometry), with no impulses (wall_contacts carry
// points, normals and overlaps, normal_impulse_Ns = 0).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/engine.h"

namespace millsim {

/// One LIGGGHTS `dump custom` snapshot (id type radius mass x y z vx vy vz omegax omegay omegaz).
struct LiggghtsDump {
  long step = 0;
  std::vector<long> id;
  std::vector<double> radius_m, mass_kg;                 ///< m, kg
  std::vector<Eigen::Vector3d> x_m, v_m_s, omega_rad_s;  ///< m, m/s, rad/s
};
/// Reads a dump file; throws InputError naming the file and line when it is not one (non-numeric step or
/// count, a count the file cannot hold, truncated, non-finite values).
LiggghtsDump read_liggghts_dump(const std::string& path);
/// The torque file of fix ave/time (step value): step -> torque. N m. Throws InputError naming the line
/// that is not "step torque".
std::map<long, double> read_liggghts_torque(const std::string& path);
/// What a LIGGGHTS log says of its runs: its "Loop time of T on P procs for N steps with A atoms" lines.
struct LiggghtsLog {
  double loop_s = 0;    ///< the loop times summed. wall s
  long steps = 0;       ///< the steps summed
  long atoms = 0;       ///< the atoms of the last loop
  int ranks = 0;        ///< the MPI ranks ("procs") of the last loop; 0: no loop line (no log, or a run cut short)
};
/// Reads the log (the readers' rule, io/input_file.h); a missing log is an empty LiggghtsLog.
LiggghtsLog read_liggghts_log(const std::string& log_path);

class LiggghtsReplay final : public Engine {
 public:
  /// Reads the case's manifest and lists its dumps; throws InputError when the directory is not a
  /// finished case of this scene and charge (dumps missing, particle count or radii differ).
  LiggghtsReplay(const Scene& scene, const Charge& charge, const std::string& case_dir);
  ~LiggghtsReplay() override;
  void step() override;
  const Frame& frame() const override;
  EngineInfo info() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace millsim
