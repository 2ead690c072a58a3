// Bounds on scene text before the TOML parser sees it, so that a hostile file is refused with a message
// instead of exhausting the stack or the memory: the text's size, and the number of parts of a dotted key
// (a = 1 under a.b.c....: every part is one nested table, and the tables are built, merged, printed
// and destroyed recursively).
#pragma once

#include <cstddef>
#include <string>

namespace millsim {

inline constexpr std::size_t kMaxSceneBytes = 4u << 20;  ///< largest scene (or include) file. bytes
inline constexpr int kMaxKeyParts = 64;                  ///< most parts of a dotted key (nesting of sections)
inline constexpr int kMaxIncludeDepth = 64;              ///< longest chain of includes

/// Throws InputError("name:line: key: ...") when `text` is longer than kMaxSceneBytes or holds a dotted
/// key (in a [section] header, before an '=', or in an inline table) of more than kMaxKeyParts parts.
void check_scene_text(const std::string& text, const std::string& name);

}  // namespace millsim
