// SceneKeysText: the plain-text reference of every scene key that `millsim keys` prints (the markdown table
// of docs/scenes.md is scene/scene_schema.h's scene_keys_markdown): per key its default and unit, its type
// and allowed values, and its meaning.
#pragma once

#include <string>

namespace millsim {

/// Three lines a key: "section.key = DEFAULT UNIT (note)", "    TYPE; allowed: ...; LIMITS", "    MEANING".
std::string scene_keys_text();

}  // namespace millsim
