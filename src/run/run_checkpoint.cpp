#include "run/run_checkpoint.h"

#include <ctime>

#include "util/build_info.h"
#include "util/error.h"

namespace millsim {

std::string utc_now() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

CheckpointInfo read_checkpoint_info(const std::string& path) {
  const Checkpoint c = read_checkpoint(path);
  CheckpointInfo i;
  try {
    const auto& h = c.header;
    if (h.at("format").get<int>() != 1) throw InputError(path + ": checkpoint format " + h.at("format").dump() + "; allowed: format 1");
    i.scene_toml = h.at("scene_toml").get<std::string>();
    i.scene_path = h.at("scene_path").get<std::string>();
    i.scene_name = h.at("scene_name").get<std::string>();
    i.engine = h.at("engine").get<std::string>();
    i.time_s = h.at("time_s").get<double>();
    i.duration_s = h.at("duration_s").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": checkpoint header lacks a field (" + e.what() + "); allowed: a checkpoint.msc written by millsim run");
  }
  return i;
}

nlohmann::json checkpoint_header(const Scene& scene, const CheckpointRun& run, const char* reason) {
  return {{"format", 1},
          {"millsim_version", MILLSIM_VERSION},
          {"git_commit", build_git_commit()},
          {"reason", reason},
          {"written_utc", utc_now()},
          {"started_utc", run.started_utc},
          {"resumed", run.resumed},
          {"scene_name", scene.name},
          {"scene_path", scene.source_path},
          {"scene_toml", scene.resolved_toml},
          {"engine", run.engine},
          {"seed", scene.run.seed},
          {"observers", run.observers},
          {"step", run.step},
          {"time_s", run.time_s},
          {"duration_s", scene.run.duration_s},
          {"wall_s", run.wall_s},
          {"not_carried", run.not_carried}};
}

void check_checkpoint_fits(const Checkpoint& c, const std::string& path, const Scene& scene, const std::string& engine, int observers) {
  const auto& h = c.header;
  if (h.value("scene_toml", std::string()) != scene.resolved_toml)
    throw InputError(path + ": the checkpoint was written for another scene (its resolved scene differs from " + scene.source_path +
                     "'s); allowed: resume with the scene the checkpoint holds (millsim run --resume DIR)");
  if (h.value("engine", std::string()) != engine)
    throw InputError(path + ": written by engine " + h.value("engine", std::string("?")) + ", this run uses " + engine);
  if (h.value("observers", -1) != observers)
    throw InputError(path + ": written by a run with " + std::to_string(h.value("observers", -1)) + " observers, this one has " +
                     std::to_string(observers) + " (a changed command line?)");
}

}  // namespace millsim
