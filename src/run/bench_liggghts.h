// The LIGGGHTS rows of `millsim bench`: the same case exported (liggghts/liggghts_case.h) and run by the
// peer code on 1 or 2 MPI ranks, timed from its own "Loop time" line, so that the ratio of the engines
// against the peer is measured in one bench invocation on one machine state.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "scene/scene.h"

namespace millsim {

/// True when `liggghts` and `mpirun` are on the PATH.
bool liggghts_available();

/// Exports `scene` (a DEM scene: LIGGGHTS runs the DEM engine's law and step) into a temporary folder, runs
/// it on `ranks` ranks with one dump at the end, and returns the bench row (case name, engine "liggghts",
/// threads = ranks, steps, wall_s = LIGGGHTS' loop time over the whole run, settling included, particle
/// steps per second, peak memory of a rank). Throws RunError when LIGGGHTS fails.
nlohmann::json run_liggghts_case(const std::string& case_name, const Scene& scene, int ranks);

}  // namespace millsim
