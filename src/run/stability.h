// Stability cases: stiff and extreme scenes that must end either in a physically sensible result or in a
// clear refusal, never in NaN, escaped particles or an energy blow-up printed as a result.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace millsim {

/// The outcome of one case for one engine.
struct StabilityResult {
  std::string name;      ///< case name
  std::string engine;    ///< "bullet" or "dem"
  std::string expected;  ///< what a correct outcome is
  std::string observed;  ///< what happened (refusal message, or the measured figures)
  bool pass = false;
  double wall_s = 0;  ///< s
};

/// The case table: the names of the cases, in the order `millsim stability` runs them.
std::vector<std::string> stability_case_names();

/// Runs one case with one engine, from the lab mill scene at `lab_scene_path`. `quick` shortens every run
/// (the test suite uses it, as does `millsim stability --quick`; a plain `millsim stability` does not).
StabilityResult run_stability_case(const std::string& name, EngineKind engine, const std::string& lab_scene_path, bool quick);

}  // namespace millsim
