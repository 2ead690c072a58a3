// TrueTypeFont: one TrueType face (DejaVu Sans from Debian's fonts-dejavu-core) rasterised by FreeType
// (libfreetype-dev) for the text in pictures, so that captions can carry θ, α and °. Deterministic: outlines
// are rendered unhinted (FT_LOAD_NO_HINTING: no hinter, no autohinter) into 8-bit coverage and blended with
// integer arithmetic, so the same text gives the same bytes on every run with the same FreeType and font.
// Compiled only when CMake finds both (MILLSIM_HAVE_TRUETYPE); render/text.h falls back to the bitmap font.
#pragma once

#include <memory>
#include <string>

#include "render/image.h"

namespace millsim::render {

class TrueTypeFont {
 public:
  /// Opens the font file; throws RunError naming the file when FreeType cannot load it.
  explicit TrueTypeFont(const std::string& path);
  ~TrueTypeFont();
  TrueTypeFont(const TrueTypeFont&) = delete;
  TrueTypeFont& operator=(const TrueTypeFont&) = delete;

  /// Advance width of one line of UTF-8 text at a pixel size (the em height). px
  int width_px(const std::string& utf8, int size_px);
  /// Ascender and descender (positive, below the baseline) at a pixel size. px
  int ascender_px(int size_px);
  int descender_px(int size_px);
  /// Draws one line of UTF-8 text with its baseline at row `baseline_y` and its pen starting at column x,
  /// blended over the image in `color`; clipped to the image. A code point the face lacks draws its
  /// missing-glyph box.
  void draw(Image& image, int x, int baseline_y, const std::string& utf8, Rgb color, int size_px);
  const std::string& path() const { return path_; }

 private:
  struct Face;  // FreeType library and face
  std::string path_;
  std::unique_ptr<Face> face_;
  void set_size(int size_px);
};

}  // namespace millsim::render
