#include "render/truetype_font.h"

#ifdef MILLSIM_HAVE_TRUETYPE

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>

#include "render/text.h"
#include "util/error.h"

namespace millsim::render {

struct TrueTypeFont::Face {
  FT_Library lib = nullptr;
  FT_Face face = nullptr;
  int size_px = 0;
  ~Face() {
    if (face) FT_Done_Face(face);
    if (lib) FT_Done_FreeType(lib);
  }
};

TrueTypeFont::TrueTypeFont(const std::string& path) : path_(path), face_(std::make_unique<Face>()) {
  if (FT_Init_FreeType(&face_->lib)) throw RunError("FreeType: cannot initialise the library");
  if (FT_New_Face(face_->lib, path.c_str(), 0, &face_->face)) throw RunError(path + ": FreeType cannot load this font file");
  if (!FT_IS_SCALABLE(face_->face)) throw RunError(path + ": not a scalable (TrueType) font");
}

TrueTypeFont::~TrueTypeFont() = default;

void TrueTypeFont::set_size(int size_px) {
  size_px = std::max(size_px, 4);
  if (face_->size_px == size_px) return;
  if (FT_Set_Pixel_Sizes(face_->face, 0, FT_UInt(size_px)))
    throw RunError(path_ + ": FreeType cannot set a size of " + std::to_string(size_px) + " px");
  face_->size_px = size_px;
}

int TrueTypeFont::ascender_px(int size_px) {
  set_size(size_px);
  return int((face_->face->size->metrics.ascender + 63) / 64);
}

int TrueTypeFont::descender_px(int size_px) {
  set_size(size_px);
  return int((-face_->face->size->metrics.descender + 63) / 64);
}

namespace {

// Unhinted outlines, no embedded bitmaps: the shapes do not depend on a hinter's choices.
constexpr FT_Int32 kLoadFlags = FT_LOAD_NO_HINTING | FT_LOAD_NO_BITMAP;

}  // namespace

int TrueTypeFont::width_px(const std::string& utf8, int size_px) {
  set_size(size_px);
  FT_Pos pen = 0;  // 26.6 fixed point
  for (char32_t cp : decode_utf8(utf8)) {
    if (FT_Load_Char(face_->face, FT_ULong(cp), kLoadFlags)) continue;
    pen += face_->face->glyph->advance.x;
  }
  return int((pen + 63) / 64);
}

void TrueTypeFont::draw(Image& im, int x, int baseline_y, const std::string& utf8, Rgb color, int size_px) {
  set_size(size_px);
  FT_Face f = face_->face;
  FT_Pos pen = FT_Pos(x) * 64;  // 26.6 fixed point; glyphs start at whole pixels (no subpixel positioning)
  for (char32_t cp : decode_utf8(utf8)) {
    if (FT_Load_Char(f, FT_ULong(cp), kLoadFlags | FT_LOAD_RENDER)) continue;
    const FT_GlyphSlot g = f->glyph;
    const FT_Bitmap& b = g->bitmap;
    const int gx = int((pen + 32) / 64) + g->bitmap_left, gy = baseline_y - g->bitmap_top;
    for (unsigned row = 0; row < b.rows; ++row)
      for (unsigned col = 0; col < b.width; ++col) {
        const int a = b.buffer[row * unsigned(b.pitch) + col];  // coverage 0-255
        const int px = gx + int(col), py = gy + int(row);
        if (a == 0 || px < 0 || py < 0 || px >= im.width || py >= im.height) continue;
        const Rgb under = im.at(px, py);
        Rgb out;
        for (int k = 0; k < 3; ++k) out[size_t(k)] = std::uint8_t((under[size_t(k)] * (255 - a) + color[size_t(k)] * a + 127) / 255);
        im.set(px, py, out);
      }
    pen += g->advance.x;
  }
}

}  // namespace millsim::render

#endif  // MILLSIM_HAVE_TRUETYPE
