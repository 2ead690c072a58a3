// StabilitySweep: `millsim stability`, the stiff and extreme cases of run/stability.h for each engine in
// turn, tabulated in DIR/stability.csv (case,engine,expected,observed,pass,wall_s) with a line a case on
// stdout as it ends.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace millsim {

/// Refuses (InputError naming `option`) a name that is not one of stability_case_names().
void check_stability_cases(const std::vector<std::string>& names, const std::string& option);

/// Runs every case with every engine from the lab mill scene at `lab_scene_path` (`quick`: the short
/// versions), writes DIR/stability.csv (DIR made if missing) and says so on stdout. Returns the number
/// of cases that failed.
int run_stability_sweep(const std::vector<std::string>& cases, const std::vector<EngineKind>& engines, const std::string& lab_scene_path, bool quick,
                        const std::string& dir);

}  // namespace millsim
