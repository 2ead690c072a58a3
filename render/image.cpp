#include "render/image.h"

#include <png.h>

#include <algorithm>
#include <cassert>
#include <cstring>

#include "util/error.h"
#include "util/output.h"

namespace millsim::render {

Image Image::filled(int width, int height, Rgb color) {
  Image im;
  im.width = width;
  im.height = height;
  im.rgb.resize(std::size_t(width) * std::size_t(height) * 3);
  for (std::size_t i = 0; i < im.rgb.size(); i += 3) std::memcpy(&im.rgb[i], color.data(), 3);
  return im;
}

Rgb Image::at(int x, int y) const {
  assert(x >= 0 && x < width && y >= 0 && y < height);
  const std::size_t i = (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

void Image::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  std::memcpy(&rgb[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3], c.data(), 3);
}

void Image::fill_rect(int x0, int y0, int x1, int y1, Rgb c) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, width), y1 = std::min(y1, height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) std::memcpy(&rgb[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3], c.data(), 3);
}

namespace {

// libpng reports errors through a callback that must not return: keep the message, jump back to encode_png.
[[noreturn]] void png_fail(png_structp png, png_const_charp msg) {
  *static_cast<std::string*>(png_get_error_ptr(png)) = msg;
  png_longjmp(png, 1);
}
void png_warn(png_structp, png_const_charp) {}
void png_append(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}
void png_no_flush(png_structp) {}

// Frees the libpng write structs however encoding ends.
struct PngWriteGuard {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngWriteGuard() { png_destroy_write_struct(&png, info ? &info : nullptr); }
};

}  // namespace

std::vector<std::uint8_t> encode_png(const Image& im) {
  if (im.width <= 0 || im.height <= 0 || im.rgb.size() != std::size_t(im.width) * std::size_t(im.height) * 3)
    throw RunError("encode_png: image of " + std::to_string(im.width) + " x " + std::to_string(im.height) + " px has " +
                   std::to_string(im.rgb.size()) + " bytes");
  std::vector<std::uint8_t> out;
  out.reserve(im.rgb.size() / 4);
  std::string error;
  PngWriteGuard g;
  g.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, png_fail, png_warn);
  if (!g.png) throw RunError("libpng: cannot create a write struct");
  g.info = png_create_info_struct(g.png);
  if (!g.info) throw RunError("libpng: cannot create an info struct");
  // A libpng error jumps back here (no C++ object is created between here and the end of encoding).
  if (setjmp(png_jmpbuf(g.png))) throw RunError("libpng: " + error);
  png_set_write_fn(g.png, &out, png_append, png_no_flush);
  // Fast settings: zlib level 1 and the "up" filter; the pictures are flat colour fields, so this costs
  // little in size and is several times faster than the defaults.
  png_set_compression_level(g.png, 1);
  png_set_filter(g.png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_set_IHDR(g.png, g.info, png_uint_32(im.width), png_uint_32(im.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE,
               PNG_FILTER_TYPE_BASE);
  png_write_info(g.png, g.info);
  // Rows are written top first, as the Image holds them.
  for (int y = 0; y < im.height; ++y) png_write_row(g.png, const_cast<png_bytep>(&im.rgb[std::size_t(y) * std::size_t(im.width) * 3]));
  png_write_end(g.png, nullptr);
  return out;
}

void write_png(const std::string& path, const Image& image) {
  const std::vector<std::uint8_t> bytes = encode_png(image);
  AtomicFile f(path);
  f.stream().write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  f.commit();
}

Image tile_horizontally(const std::vector<Image>& images, int gap_px, Rgb background) {
  if (images.empty()) return {};
  gap_px = std::max(gap_px, 0);
  // Width is the sum of the widths and the gaps; height the tallest image.
  int w = gap_px * int(images.size() - 1), h = 0;
  for (const Image& im : images) w += im.width, h = std::max(h, im.height);
  Image out = Image::filled(w, h, background);
  // Copy each image's rows into place, left to right.
  int x0 = 0;
  for (const Image& im : images) {
    for (int y = 0; y < im.height; ++y)
      std::memcpy(&out.rgb[(std::size_t(y) * std::size_t(w) + std::size_t(x0)) * 3], &im.rgb[std::size_t(y) * std::size_t(im.width) * 3],
                  std::size_t(im.width) * 3);
    x0 += im.width + gap_px;
  }
  return out;
}

Image tile_grid(const std::vector<Image>& images, int columns, int gap_px, Rgb background) {
  if (images.empty()) return {};
  gap_px = std::max(gap_px, 0);
  columns = std::clamp(columns, 1, int(images.size()));
  const int rows = (int(images.size()) + columns - 1) / columns;
  int cw = 0, ch = 0;
  for (const Image& im : images) cw = std::max(cw, im.width), ch = std::max(ch, im.height);
  const int w = columns * cw + (columns - 1) * gap_px, h = rows * ch + (rows - 1) * gap_px;
  Image out = Image::filled(w, h, background);
  for (size_t k = 0; k < images.size(); ++k) {
    const Image& im = images[k];
    const int x0 = int(k % size_t(columns)) * (cw + gap_px), y0 = int(k / size_t(columns)) * (ch + gap_px);
    for (int y = 0; y < im.height; ++y)
      std::memcpy(&out.rgb[(std::size_t(y0 + y) * std::size_t(w) + std::size_t(x0)) * 3], &im.rgb[std::size_t(y) * std::size_t(im.width) * 3],
                  std::size_t(im.width) * 3);
  }
  return out;
}

}  // namespace millsim::render
