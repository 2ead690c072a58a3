#include "run/run_resume.h"

#include <filesystem>

#include "run/runner.h"
#include "scene/scene_loader.h"

namespace millsim {

Scene scene_of_checkpoint(const std::string& checkpoint) {
  const CheckpointInfo info = read_checkpoint_info(checkpoint);
  Scene scene = load_scene_text(info.scene_toml, info.scene_path.empty() ? info.scene_name : info.scene_path, {},
                                std::filesystem::path(info.scene_path).parent_path().string());
  scene.source_path = info.scene_path;
  return scene;
}

}  // namespace millsim
