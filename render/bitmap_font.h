// BitmapFont: a built-in 5 x 9 pixel font for the printable ASCII characters 32-126 and the symbols
// ° α θ ω (captions and labels when millsim has no TrueType font, see render/text.h), drawn straight into
// an Image. Text is UTF-8. No font files, no dependencies.
// A glyph's cap height is rows 0-6; rows 7-8 hold descenders (g, j, p, q, y, comma).
#pragma once

#include <string>

#include "render/image.h"

namespace millsim::render {

/// Glyph size at scale 1. px
inline constexpr int kGlyphWidth = 5, kGlyphHeight = 9;
/// Advance from one character to the next (glyph plus one column of spacing) and line height at scale 1. px
inline constexpr int kGlyphAdvance = 6, kLineHeight = 11;

/// True when pixel (col, row) of a code point's glyph is set; code points the font lacks are drawn as '?'.
bool glyph_pixel(char32_t code_point, int col, int row);
/// The same for one byte (an ASCII character; bytes 127-255 are drawn as '?').
bool glyph_pixel(char c, int col, int row);

/// Width of a one-line UTF-8 text at the given integer scale (each font pixel becomes scale x scale). px
int text_width_px(const std::string& text, int scale);

/// Draws one line of text with its top-left corner at (x, y) (row 0 at the top), clipped to the image.
void draw_text(Image& image, int x, int y, const std::string& text, Rgb color, int scale);

}  // namespace millsim::render
