#include "run/run_manifest.h"

#include <thread>

#include "util/build_info.h"

namespace millsim {

nlohmann::json run_manifest(const RunPlan& plan, const LiveRun& run) {
  const Scene& scene = plan.scene;
  const EngineInfo& e = plan.context().engine;
  const ChargeReport& c = plan.charge.report;
  nlohmann::json m;
  // How the program was built and called.
  m["millsim_version"] = MILLSIM_VERSION;
  m["git_commit"] = build_git_commit();
  m["compiler"] = build_compiler();
  m["bullet_version"] = bullet_version();
  m["bullet_build"] = bullet_build();
  m["host"] = host_name();
  m["build_type"] = MILLSIM_BUILD_TYPE;
  m["bullet_precision"] = MILLSIM_BULLET_PRECISION;
  m["command_line"] = plan.options.command_line;
  // When, and what a resumed run could not carry.
  m["started_utc"] = run.started_utc();
  m["resumed"] = run.resumed();
  if (!run.resumed().empty() && !plan.engine->restore_caveat().empty()) m["resume_not_carried"] = plan.engine->restore_caveat();
  m["hardware_threads"] = std::thread::hardware_concurrency();
  // What ran.
  m["scene_path"] = scene.source_path;
  m["scene_name"] = scene.name;
  m["seed"] = scene.run.seed;
  m["engine"] = {{"name", e.name}, {"precision", e.precision}, {"threads", e.threads}, {"dt_s", e.dt_s}, {"dt_rule", e.dt_rule}, {"settings", e.settings}};
  m["charge"] = {{"balls", c.balls}, {"coal", c.coal}, {"ball_mass_kg", c.ball_mass_kg}, {"coal_mass_kg", c.coal_mass_kg}};
  m["resolved_scene_toml"] = scene.resolved_toml;
  return m;
}

}  // namespace millsim
