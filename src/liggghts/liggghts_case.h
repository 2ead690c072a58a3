// LiggghtsCase: a scene exported as a LIGGGHTS 3.8 case that runs under MPI (`mpirun -np N liggghts`),
// with the same charge (millsim's particles, one by one), the same drum (STL meshes of the staves, the
// lifter bars and the end walls, turning with the spin-up ramp of the scene) and the same linear
// spring-dashpot law as millsim's DEM engine (LIGGGHTS `hooke/stiffness`, limitForce on, tangential
// history: k_n, k_t, damping and friction per pair type from DemContactModel). The case writes particle
// dumps and the drum torque on a fixed interval; `millsim analyse liggghts` reads them back.
//
// Files: in.mill (the input script, its mapping stated in comments), particles.data, meshes/shell.stl,
// meshes/liner.stl (when the scene has lifters), meshes/end_walls.stl, run.sh, millsim_case.json.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "charge/charge.h"
#include "scene/scene.h"

namespace millsim {

struct LiggghtsCaseOptions {
  int ranks = 2;            ///< MPI ranks run.sh starts (NP in the environment overrides)
  double dump_every_s = 0;  ///< particle dump and torque interval (0: the scene's outputs.timeseries_every_s). s
};

/// What was written (also stored as millsim_case.json).
struct LiggghtsCaseInfo {
  double dt_s = 0;            ///< LIGGGHTS time step (the DEM engine's). s
  long settle_steps = 0;      ///< steps with the drum at rest
  long total_steps = 0;       ///< settle + rotation steps
  long dump_every_steps = 0;  ///< dump and torque interval. steps
  long dumps = 0;             ///< dumps the run writes (step 0 included)
  int particles = 0;
  nlohmann::json manifest;  ///< the content of millsim_case.json
};

/// Writes the case into `dir` (created). The scene is a DEM scene (engine.kind = dem, as millsim export
/// sets it): its time step is the one the DEM engine would run with. Throws InputError for scenes the
/// export cannot express (another engine, a DEM step above the stable limit, a dump interval that is not a
/// whole number of steps).
LiggghtsCaseInfo write_liggghts_case(const Scene& scene, const Charge& charge, const std::string& dir, const LiggghtsCaseOptions& options);

/// The case manifest of a case directory (millsim_case.json); throws InputError naming the file when it is missing or bad.
nlohmann::json read_liggghts_manifest(const std::string& dir);

}  // namespace millsim
