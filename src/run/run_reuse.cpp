#include "run/run_reuse.h"

#include <filesystem>

#include "io/checkpoint_file.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim {
namespace {

/// What a checkpoint in `dir` is worth: Resume when it is of `scene`, else Start with the reason.
ReuseDecision checkpoint_decision(const std::string& ck, const Scene& scene) {
  ReuseDecision d;
  try {
    const Checkpoint c = read_checkpoint(ck);  // the reader rule (io/input_file.h) is its own
    const auto it = c.header.find("scene_toml");
    if (it == c.header.end() || !it->is_string()) {
      d.why = "its checkpoint names no scene";
    } else if (same_sweep_scene(it->get<std::string>(), scene)) {
      d.reuse = RunReuse::Resume;
      d.why = "stopped before, checkpoint found";
    } else {
      d.why = "its checkpoint is of another scene";
    }
  } catch (const InputError& e) {
    d.why = std::string("its checkpoint is unreadable: ") + e.what();
  } catch (const std::exception& e) {
    d.why = std::string("its checkpoint cannot be read: ") + e.what();
  }
  return d;
}

}  // namespace

ReuseDecision decide_run_reuse(const std::string& dir, const Scene& scene, const KeptFilesCheck& files) {
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) return {RunReuse::Start, "new", std::nullopt};
  KeptRun kept = check_kept_run(dir, scene, files);
  if (kept.summary) return {RunReuse::Keep, "finished before", std::move(kept.summary)};
  const std::string ck = join_path(dir, kCheckpointName);
  if (std::filesystem::symlink_status(ck, ec).type() != std::filesystem::file_type::not_found) return checkpoint_decision(ck, scene);
  return {RunReuse::Start, kept.why, std::nullopt};
}

void relocate_checkpoint(const std::string& dir, const Scene& scene) {
  const std::string ck = join_path(dir, kCheckpointName);
  Checkpoint c = read_checkpoint(ck);
  const auto it = c.header.find("scene_toml");
  if (it == c.header.end() || !it->is_string() || it->get<std::string>() == scene.resolved_toml) return;
  if (!same_sweep_scene(it->get<std::string>(), scene)) throw InputError(ck + ": written for another scene");
  c.header["scene_toml"] = scene.resolved_toml;
  write_checkpoint(ck, c);
}

const char* run_reuse_name(RunReuse r) { return r == RunReuse::Keep ? "keep" : r == RunReuse::Resume ? "resume" : "start"; }

}  // namespace millsim
