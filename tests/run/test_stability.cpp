// The stability cases (short versions) for each engine: a sensible result or a clear refusal.
#include <doctest/doctest.h>

#include "run/stability.h"

using namespace millsim;

TEST_SUITE("stability") {
  TEST_CASE("every stability case passes with Bullet (short versions)") {
    for (const auto& name : stability_case_names()) {
      const StabilityResult r = run_stability_case(name, EngineKind::Bullet, MILLSIM_SCENES_DIR "/lab/lab_mill.toml", true);
      INFO(name << ": expected " << r.expected << "; observed " << r.observed);
      CHECK(r.pass);
    }
  }
}

TEST_CASE("every stability case passes with the spring-dashpot engine (short versions)" * doctest::test_suite("stability")) {
  // ~50 s on 2 cores: the DEM's steps are 35 us on the lab mill.
  for (const auto& name : stability_case_names()) {
    const StabilityResult r = run_stability_case(name, EngineKind::Dem, MILLSIM_SCENES_DIR "/lab/lab_mill.toml", true);
    INFO(name << ": expected " << r.expected << "; observed " << r.observed);
    CHECK(r.pass);
  }
}
