// Image: an 8-bit RGB picture held in memory, top row first, and the PNG file it is written to.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace millsim::render {

/// An RGB colour, 8 bits a channel.
using Rgb = std::array<std::uint8_t, 3>;

/// An RGB8 image, rows top to bottom, pixels left to right, 3 bytes a pixel.
struct Image {
  int width = 0;                  ///< px
  int height = 0;                 ///< px
  std::vector<std::uint8_t> rgb;  ///< width * height * 3 bytes, row 0 at the top

  /// An image of the given size filled with one colour.
  static Image filled(int width, int height, Rgb color);
  /// The colour at column x, row y (row 0 at the top). Asserts that (x, y) is inside.
  Rgb at(int x, int y) const;
  /// Sets the pixel at column x, row y; pixels outside the image are ignored.
  void set(int x, int y, Rgb c);
  /// Fills the rectangle [x0, x1) x [y0, y1), clipped to the image.
  void fill_rect(int x0, int y0, int x1, int y1, Rgb c);
};

/// Writes a PNG (8-bit RGB, no interlace, fast zlib level) atomically: under a temporary name, renamed
/// when complete. Throws RunError naming the path when it cannot be written.
void write_png(const std::string& path, const Image& image);

/// Encodes an image as PNG bytes in memory (what write_png writes).
std::vector<std::uint8_t> encode_png(const Image& image);

/// Places images side by side, top-aligned, with gap_px columns of background between them. Images of
/// different heights are padded below with the background colour.
Image tile_horizontally(const std::vector<Image>& images, int gap_px, Rgb background = {255, 255, 255});

/// Places images in a grid of `columns` columns, row by row (the study's 2 x 2 Fig. 5), gap_px of background
/// between cells; every cell is as wide as the widest image and as tall as the tallest, an image at its
/// cell's top left. A last row that is not full is left-aligned.
Image tile_grid(const std::vector<Image>& images, int columns, int gap_px, Rgb background = {255, 255, 255});

}  // namespace millsim::render
