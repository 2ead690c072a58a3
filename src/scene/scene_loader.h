// Scene loading: TOML files (with `include` of a base scene), command-line overrides, validation.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace millsim {

/// Loads, merges and validates a scene file.
///   path: the scene file; it may hold `include = "base.toml"` (or a list), resolved relative to it,
///         whose keys it overrides.
///   overrides: "section.key=value" strings (the command line's --set), applied last; value is a TOML
///         value (numbers, true/false, "strings"; a bare word is taken as a string).
/// Throws InputError("file:line: key: what is wrong; allowed: ...") on any bad input.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

/// As load_scene, from TOML text (tests embed tiny scenes this way). `name` stands for the file name in
/// messages; includes are resolved relative to `base_dir`.
Scene load_scene_text(const std::string& toml_text, const std::string& name, const std::vector<std::string>& overrides = {},
                      const std::string& base_dir = ".");

}  // namespace millsim
