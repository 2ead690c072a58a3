#include "run/run_checkpoint.h"

#include <cmath>
#include <ctime>
#include <limits>

#include "io/json_input.h"
#include "util/build_info.h"
#include "util/error.h"

namespace millsim {

std::string utc_now() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

CheckpointInfo checkpoint_info(const Checkpoint& c, const std::string& path) {
  const JsonField h(c.header, path + ": header");
  const std::string by_run = "the value millsim run writes (resume a checkpoint.msc as the run left it)";
  if (h.at("format").integer(0, 1 << 30) != 1) h.at("format").fail("checkpoint format " + h.at("format").json().dump(), "format 1");
  CheckpointInfo i;
  i.scene_toml = h.at("scene_toml").string();
  i.scene_path = h.at("scene_path").string();
  i.scene_name = h.at("scene_name").string();
  i.engine = h.at("engine").string();
  i.observers = int(h.at("observers").integer(0, 1000));
  i.step = h.at("step").integer(0, std::numeric_limits<std::int64_t>::max());
  i.time_s = h.at("time_s").number();
  i.duration_s = h.at("duration_s").number();
  i.wall_s = h.at("wall_s").number();
  i.started_utc = h.at("started_utc").string();
  const JsonField resumed = h.at("resumed");
  i.resumed = resumed.array();
  for (size_t k = 0; k < i.resumed.size(); ++k) JsonField(i.resumed[k], path + ": header", resumed.key() + "[" + std::to_string(k) + "]").object();
  if (!std::isfinite(i.time_s)) h.at("time_s").fail("not finite", by_run);
  if (!std::isfinite(i.duration_s)) h.at("duration_s").fail("not finite", by_run);
  if (!(i.wall_s >= 0 && std::isfinite(i.wall_s))) h.at("wall_s").fail("not a finite time >= 0", by_run);
  return i;
}

CheckpointInfo read_checkpoint_info(const std::string& path) { return checkpoint_info(read_checkpoint(path), path); }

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

void check_checkpoint_fits(const CheckpointInfo& c, const std::string& path, const Scene& scene, const std::string& engine, int observers) {
  if (c.scene_toml != scene.resolved_toml)
    throw InputError(path + ": the checkpoint was written for another scene (its resolved scene differs from " + scene.source_path +
                     "'s); allowed: resume with the scene the checkpoint holds (millsim run --resume DIR)");
  if (c.engine != engine) throw InputError(path + ": written by engine " + c.engine + ", this run uses " + engine);
  if (c.observers != observers)
    throw InputError(path + ": written by a run with " + std::to_string(c.observers) + " observers, this one has " + std::to_string(observers) +
                     " (a changed command line?)");
}

}  // namespace millsim
