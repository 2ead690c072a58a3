#include "run/liggghts_analysis.h"

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>

#include "liggghts/liggghts_case.h"
#include "liggghts/liggghts_replay.h"
#include "scene/scene_loader.h"
#include "util/output.h"

namespace millsim {
namespace {

/// Adds the LIGGGHTS run's own facts to the summary.
class CaseFacts final : public Observer {
 public:
  CaseFacts(nlohmann::json manifest, LiggghtsLog log) : m_(std::move(manifest)), log_(log) {}
  void observe(const Frame&) override {}
  void finish(Measurements& j, bool) override {
    // read_liggghts_manifest has checked these fields' types.
    const double dt = m_["dt_s"].get<double>(), steps = m_["total_steps"].get<double>();
    j.put_number("liggghts_dt_s", dt);
    j.put_count("liggghts_steps", m_["total_steps"].get<std::int64_t>());
    // The ranks LIGGGHTS ran on, as its log says; the export's --np only when the log says nothing.
    j.put_count("liggghts_ranks", log_.ranks > 0 ? log_.ranks : m_.value("ranks", 1));
    j.put_text("liggghts_ranks_from", log_.ranks > 0 ? "log.liggghts" : "the export's --np (no loop line in log.liggghts)");
    j.put_number("liggghts_wall_s", log_.loop_s);
    const double sim = steps * dt;
    j.put_number("liggghts_wall_s_per_simulated_s", sim > 0 ? log_.loop_s / sim : 0.0);
    j.put_number("liggghts_particle_steps_per_s", log_.loop_s > 0 ? steps * m_["particles"].get<double>() / log_.loop_s : 0.0);
  }

 private:
  nlohmann::json m_;
  LiggghtsLog log_;  // what LIGGGHTS's log says: loop time (wall s) and ranks
};

}  // namespace

RunOutcome analyse_liggghts_case(const std::string& dir, const std::string& out_dir) {
  const nlohmann::json m = read_liggghts_manifest(dir);
  // The scene as exported (its name is the exported scene's; messages name the manifest it came from).
  const Scene scene = load_scene_text(m["resolved_scene_toml"].get<std::string>(), m["scene_name"].get<std::string>() + ".toml",
                                      {"outputs.shell_sensor=false", "outputs.vibration.enabled=false", "outputs.collision_spectrum=false"});
  CaseFacts facts(m, read_liggghts_log(join_path(dir, "log.liggghts")));
  RunOptions ro;
  ro.out_dir = out_dir;
  ro.command_line = "millsim analyse liggghts " + dir;
  ro.extra_observers = {&facts};
  ro.engine_factory = [&](const Scene& s, const Charge& c) { return std::make_unique<LiggghtsReplay>(s, c, dir); };
  return run_scene(scene, ro);
}

}  // namespace millsim
