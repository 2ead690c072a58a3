// RunResume: what `millsim run --resume DIR` continues: the run whose checkpoint is DIR/checkpoint.msc
// (io/checkpoint_file.h), with the scene exactly as that run was set up.
#pragma once

#include <string>

#include "scene/scene.h"

namespace millsim {

/// The scene of the run a checkpoint continues: the resolved scene it recorded, includes resolved beside
/// the file it was read from, source_path as it was. Throws InputError naming the file when it is not a
/// usable checkpoint.
Scene scene_of_checkpoint(const std::string& checkpoint);

}  // namespace millsim
