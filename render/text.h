// Text: one line of UTF-8 text in a picture (captions, labels, keys). Drawn in DejaVu Sans through FreeType
// (render/truetype_font.h) when millsim was built with it (CMake option MILLSIM_TRUETYPE, Debian packages
// libfreetype-dev and fonts-dejavu-core) and the font file is readable; otherwise in the built-in bitmap
// font (render/bitmap_font.h), which has θ, α, ω and ° besides ASCII. Either way deterministic: the same
// text gives the same pixels on every run.
#pragma once

#include <string>

#include "render/image.h"

namespace millsim::render {

/// Code points of a UTF-8 string; a malformed or truncated sequence gives U+FFFD for its first byte.
std::u32string decode_utf8(const std::string& utf8);

/// True when text is drawn in the TrueType font (false: the bitmap font).
bool text_is_truetype();
/// What draws the text: "DejaVu Sans (FreeType 2.12.1, /usr/share/...)" or "built-in 5 x 9 bitmap font".
std::string text_font_description();

/// Height of a line of text at an integer scale (1 at 360 px of picture height; the layouts' text_scale). px
int text_line_height_px(int scale);
/// Width of one line of text at a scale. px
int text_width_px_at(const std::string& utf8, int scale);
/// Draws one line of text with the top of its line box at row y and its left edge at column x, clipped to
/// the image.
void draw_label(Image& image, int x, int y, const std::string& utf8, Rgb color, int scale);

}  // namespace millsim::render
