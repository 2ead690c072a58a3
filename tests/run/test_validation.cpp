// Validation against the paper's numbers (ctest -L validation; ~2 minutes, not in the default run): the
// paper's ball-only mill with each engine must cataract, draw a power near Bond's, balance its torque,
// lose no ball, and detach its outer balls at the theory's angle, as the paper says its DEM did (the liner
// of the paper scenes was chosen for that, docs/liners.md). Whether theta_B lies below the theory, as the
// paper found, is what the study judges (report.md); here it is reported, not required.
#include <doctest/doctest.h>

#include "run/runner.h"
#include "scene/scene_loader.h"
#include "theory/theory.h"

#include <cmath>

using namespace millsim;

namespace {
void check_paper_fill0(const std::string& engine) {
  const Scene s =
      load_scene(MILLSIM_SCENES_DIR "/paper/fill0.toml", {"engine.kind=" + engine, "run.settle_s=1.0", "run.startup_s=1.0", "run.duration_s=3.0"});
  const RunOutcome out = run_scene(s, RunOptions{});
  const auto& j = out.summary;
  const double theory = theory_at_fill(s, 0.0, CosAlphaRounding::Exact).theta_deg;
  INFO(engine << ": power " << j.number("power_kW_full_mill") << " kW (Bond " << j.number("bond_power_kW") << "), cataracting fraction "
              << j.number("cataracting_ball_fraction") << ", torque balance " << j.number("torque_balance_rel_error") << ", theta_B "
              << j.number("theta_B_median_deg") << " vs theory " << theory);
  MESSAGE(engine << ": power " << j.number("power_kW_full_mill") << " kW, theta_B " << j.number("theta_B_median_deg") << " deg (theory " << theory
                 << ")");
  REQUIRE_FALSE(out.failed);
  CHECK(j.count("escaped") == 0);
  CHECK(j.number("power_kW_full_mill") > 450.0);  // issue 3: 450-650 kW; Bond's formula ~560-600 kW
  CHECK(j.number("power_kW_full_mill") < 650.0);
  CHECK(j.number("torque_balance_rel_error") < 0.02);
  CHECK(j.text("regime") == "cataracting");  // the outer balls are thrown above the axis
  CHECK(j.number("highest_cataract_z_m") > 0.5);
  const double detach = theory_at_fill(s, 0.0, CosAlphaRounding::Exact).detach_theta_deg;
  CHECK(std::abs(j.number("detach_theta_median_deg") - detach) < 6.0);  // the paper: detachment as the theory's
  CHECK(j.count("flights_landing") > 100);
}
}  // namespace

TEST_SUITE("validation") {
  TEST_CASE("the paper's ball-only mill with Bullet: cataracting, 450-650 kW, torque balance, detachment at the theory's") { check_paper_fill0("bullet"); }
  TEST_CASE("the paper's ball-only mill with the DEM: cataracting, 450-650 kW, torque balance, detachment at the theory's") { check_paper_fill0("dem"); }
}
