#include "render/text.h"

#include <memory>
#include <mutex>

#include "render/bitmap_font.h"
#include "render/truetype_font.h"

#ifdef MILLSIM_HAVE_TRUETYPE
#include <ft2build.h>
#include FT_FREETYPE_H
#endif

namespace millsim::render {

std::u32string decode_utf8(const std::string& s) {
  std::u32string out;
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const int n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    char32_t cp = n == 1 ? c : n == 2 ? (c & 0x1f) : n == 3 ? (c & 0x0f) : (c & 0x07);
    bool ok = n > 0 && i + size_t(n) <= s.size();
    for (int k = 1; ok && k < n; ++k) {
      const unsigned char d = static_cast<unsigned char>(s[i + size_t(k)]);
      ok = (d >> 6) == 0x2;
      cp = (cp << 6) | (d & 0x3f);
    }
    if (ok) {
      out.push_back(cp);
      i += size_t(n);
    } else {
      out.push_back(U'\uFFFD');
      ++i;
    }
  }
  return out;
}

namespace {

// TrueType size per text scale: a 10 px em at scale 1 has about the bitmap font's cap height. px
constexpr int kEmPerScale = 10;

#ifdef MILLSIM_HAVE_TRUETYPE
// The one font of the process, loaded on first use; FreeType faces are not shared between threads, so
// every use holds the lock.
std::mutex g_font_mutex;
TrueTypeFont* font() {
  static std::unique_ptr<TrueTypeFont> f = []() -> std::unique_ptr<TrueTypeFont> {
    try {
      return std::make_unique<TrueTypeFont>(MILLSIM_FONT_FILE);
    } catch (const std::exception&) {
      return nullptr;  // the font file went missing after the build: the bitmap font draws
    }
  }();
  return f.get();
}
#endif

}  // namespace

bool text_is_truetype() {
#ifdef MILLSIM_HAVE_TRUETYPE
  std::lock_guard<std::mutex> lock(g_font_mutex);
  return font() != nullptr;
#else
  return false;
#endif
}

std::string text_font_description() {
#ifdef MILLSIM_HAVE_TRUETYPE
  std::lock_guard<std::mutex> lock(g_font_mutex);
  if (font())
    return "DejaVu Sans (FreeType " + std::to_string(FREETYPE_MAJOR) + "." + std::to_string(FREETYPE_MINOR) + "." + std::to_string(FREETYPE_PATCH) +
           ", " + font()->path() + ")";
#endif
  return "built-in 5 x 9 bitmap font";
}

int text_line_height_px(int scale) {
#ifdef MILLSIM_HAVE_TRUETYPE
  std::lock_guard<std::mutex> lock(g_font_mutex);
  if (TrueTypeFont* f = font()) return f->ascender_px(kEmPerScale * scale) + f->descender_px(kEmPerScale * scale);
#endif
  return kLineHeight * scale;
}

int text_width_px_at(const std::string& utf8, int scale) {
#ifdef MILLSIM_HAVE_TRUETYPE
  std::lock_guard<std::mutex> lock(g_font_mutex);
  if (TrueTypeFont* f = font()) return f->width_px(utf8, kEmPerScale * scale);
#endif
  return text_width_px(utf8, scale);
}

void draw_label(Image& image, int x, int y, const std::string& utf8, Rgb color, int scale) {
#ifdef MILLSIM_HAVE_TRUETYPE
  std::lock_guard<std::mutex> lock(g_font_mutex);
  if (TrueTypeFont* f = font()) {
    f->draw(image, x, y + f->ascender_px(kEmPerScale * scale), utf8, color, kEmPerScale * scale);
    return;
  }
#endif
  draw_text(image, x, y, utf8, color, scale);
}

}  // namespace millsim::render
