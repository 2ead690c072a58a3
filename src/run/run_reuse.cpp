#include "run/run_reuse.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "io/checkpoint_file.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim {
namespace {

bool read_json(const std::string& path, nlohmann::json& out) {
  std::ifstream in(path);
  if (!in) return false;
  try {
    out = nlohmann::json::parse(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
    return out.is_object();
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

}  // namespace

RunReuse run_reuse(const std::string& dir, const std::string& resolved_toml, std::string* why) {
  const auto say = [&](RunReuse r, const char* w) {
    if (why) *why = w;
    return r;
  };
  nlohmann::json summary, manifest;
  const bool has_summary = read_json(join_path(dir, "summary.json"), summary), has_manifest = read_json(join_path(dir, "manifest.json"), manifest);
  const bool same_scene = has_manifest && manifest.value("resolved_scene_toml", std::string()) == resolved_toml;
  if (has_summary && same_scene && summary.value("partial", true) == false) return say(RunReuse::Keep, "finished before");
  const std::string ck = join_path(dir, kCheckpointName);
  if (std::filesystem::exists(ck)) {
    try {
      const Checkpoint c = read_checkpoint(ck);
      if (c.header.value("scene_toml", std::string()) == resolved_toml) return say(RunReuse::Resume, "stopped before, checkpoint found");
      return say(RunReuse::Start, "its checkpoint is of another scene");
    } catch (const InputError&) {
      return say(RunReuse::Start, "its checkpoint is unreadable");
    }
  }
  if (has_summary && !same_scene) return say(RunReuse::Start, "it holds another scene");
  if (has_summary) return say(RunReuse::Start, "it stopped without a checkpoint");
  return say(RunReuse::Start, "new");
}

const char* run_reuse_name(RunReuse r) { return r == RunReuse::Keep ? "keep" : r == RunReuse::Resume ? "resume" : "start"; }

}  // namespace millsim
