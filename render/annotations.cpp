#include "render/annotations.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "render/color_map.h"
#include "render/palette.h"
#include "render/text.h"

namespace millsim::render {
namespace {

/// Blends colour c over pixel (x, y) with coverage k/16 (0-16 subsamples).
void blend(Image& im, int x, int y, Rgb c, int k) {
  if (k <= 0 || x < 0 || y < 0 || x >= im.width || y >= im.height) return;
  const Rgb u = im.at(x, y);
  Rgb o;
  for (size_t i = 0; i < 3; ++i) o[i] = std::uint8_t((u[i] * (16 - k) + c[i] * k + 8) / 16);
  im.set(x, y, o);
}

/// Fills the pixels of the box [x0, x1) x [y0, y1) by the share of their 4 x 4 subsamples `inside`
/// (picture coordinates, pixel i spanning [i, i + 1)) holds.
template <class Inside>
void fill_shape(Image& im, double x0, double y0, double x1, double y1, Rgb c, const Inside& inside) {
  for (int y = int(std::floor(y0)); y < int(std::ceil(y1)); ++y)
    for (int x = int(std::floor(x0)); x < int(std::ceil(x1)); ++x) {
      int k = 0;
      for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx) k += inside(x + (sx + 0.5) / 4, y + (sy + 0.5) / 4);
      blend(im, x, y, c, k);
    }
}

/// A sphere's swatch: a disc lit as the renderer lights the spheres (from the upper left, in front).
void draw_sphere_swatch(Image& im, double cx, double cy, double r, Rgb base, double shine) {
  const double lx = -0.35, ly = 0.55, lz = 0.76, ln = std::sqrt(lx * lx + ly * ly + lz * lz);
  const double hx = lx / ln, hy = ly / ln, hz = lz / ln + 1, hn = std::sqrt(hx * hx + hy * hy + hz * hz);
  for (int y = int(std::floor(cy - r)); y < int(std::ceil(cy + r)); ++y)
    for (int x = int(std::floor(cx - r)); x < int(std::ceil(cx + r)); ++x) {
      int k = 0;
      for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx) {
          const double dx = (x + (sx + 0.5) / 4 - cx) / r, dy = (y + (sy + 0.5) / 4 - cy) / r;
          k += dx * dx + dy * dy <= 1;
        }
      if (!k) continue;
      // Shade at the pixel centre (clamped onto the disc); picture rows grow downwards, the normal's y up.
      double dx = (x + 0.5 - cx) / r, dy = -(y + 0.5 - cy) / r;
      const double d2 = std::min(dx * dx + dy * dy, 1.0);
      const double nz = std::sqrt(1 - d2);
      const double diffuse = std::max(0.0, (dx * lx + dy * ly + nz * lz) / ln);
      const double spec = shine * std::pow(std::max(0.0, (dx * hx + dy * hy + nz * hz) / hn), 40.0);
      Rgb c;
      for (size_t i = 0; i < 3; ++i) c[i] = std::uint8_t(std::lround(std::min(255.0, base[i] * (0.30 + 0.70 * diffuse) + 255.0 * spec)));
      blend(im, x, y, c, k);
    }
}

std::string speed_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, v == 0 ? "0 m/s" : "%.1f m/s", v);
  return buf;
}

// The speed colour bar (fast at the top) with its labels and a title.
void draw_color_bar(Image& im, const ViewLayout& L, double v_max) {
  const PixelRect& b = L.color_bar;
  const int h = b.y1 - b.y0, s = L.text_scale, line = text_line_height_px(s);
  for (int y = b.y0; y < b.y1; ++y) im.fill_rect(b.x0, y, b.x1, y + 1, speed_color(1.0 - (y - b.y0 + 0.5) / h));
  // A one-pixel frame round the bar.
  im.fill_rect(b.x0 - 1, b.y0 - 1, b.x1 + 1, b.y0, palette::kText);
  im.fill_rect(b.x0 - 1, b.y1, b.x1 + 1, b.y1 + 1, palette::kText);
  im.fill_rect(b.x0 - 1, b.y0, b.x0, b.y1, palette::kText);
  im.fill_rect(b.x1, b.y0, b.x1 + 1, b.y1, palette::kText);
  // Labels at the top, middle and bottom, with a tick each; the title above.
  const int lx = b.x1 + 5 * s;
  for (int k = 0; k <= 2; ++k) {
    const int y = b.y1 - (k * h) / 2;
    im.fill_rect(b.x1, y - 1 + (k == 0), b.x1 + 2 * s, y + (k == 0), palette::kText);
    draw_label(im, lx, y - line / 2, speed_label(v_max * k / 2.0), palette::kText, s);
  }
  draw_label(im, b.x0, b.y0 - line - 3 * s, "speed", palette::kText, s);
}

// The species key: a lit swatch of each species and its name.
void draw_species_key(Image& im, const ViewLayout& L) {
  const PixelRect& k = L.species_key;
  const int s = L.text_scale, line = text_line_height_px(s), pad = 3 * s;
  const struct {
    Rgb color;
    double shine;
    const char* name;
  } rows[] = {{palette::kBall, 0.35, "steel ball"}, {palette::kCoal, 0.15, "coal"}};
  for (int i = 0; i < 2; ++i) {
    const int y = k.y0 + i * (line + pad);
    draw_sphere_swatch(im, k.x0 + 0.5 * line, y + 0.5 * line, 0.42 * line, rows[i].color, rows[i].shine);
    draw_label(im, k.x0 + line + pad, y, rows[i].name, palette::kText, s);
  }
}

// The scale bar with end ticks and its length above it.
void draw_scale_bar(Image& im, const ViewLayout& L) {
  const PixelRect& b = L.scale_bar;
  const int s = L.text_scale, line = text_line_height_px(s), tick = 2 * (b.y1 - b.y0);
  im.fill_rect(b.x0, b.y0, b.x1, b.y1, palette::kText);
  im.fill_rect(b.x0, b.y1 - tick, b.x0 + std::max(1, s), b.y1, palette::kText);
  im.fill_rect(b.x1 - std::max(1, s), b.y1 - tick, b.x1, b.y1, palette::kText);
  char label[32];
  std::snprintf(label, sizeof label, "%g m", L.scale_bar_m);
  const int tw = text_width_px_at(label, s);
  draw_label(im, std::max(0, (b.x0 + b.x1 - tw) / 2), b.y1 - tick - line - s, label, palette::kText, s);
}

// The rotation arrow: an arc about the axis, clockwise as the drum turns (the shell at the bottom moves
// towards -y, to the left), with its head at the end and "rotation" at its start.
void draw_rotation_arrow(Image& im, const ViewLayout& L) {
  const double deg = std::numbers::pi / 180.0;
  const double R = L.arrow_radius_px, cx = L.axis_col, cy = L.axis_row;
  const int s = L.text_scale, line = text_line_height_px(s);
  const double half_w = std::max(1.0, 0.09 * line), head_len = 0.75 * line, head_w = 0.6 * line;
  const double a_from = L.arrow_from_deg * deg, a_to = L.arrow_to_deg * deg;
  // The arc stops where the head's base is; the head's tip lies on along the clockwise tangent.
  const double a_end = a_to + head_len / R;
  const auto point = [&](double a, double r) { return std::pair<double, double>{cx + r * std::cos(a), cy - r * std::sin(a)}; };
  const double lo = std::min(a_from, a_end), hi = std::max(a_from, a_end);
  fill_shape(im, cx + (R - half_w) * std::cos(std::max(std::abs(lo), std::abs(hi))) - 1, cy - (R + half_w) * std::sin(hi) - 1, cx + R + half_w + 1,
             cy - (R + half_w) * std::sin(lo) + 1, palette::kText, [&](double x, double y) {
               const double dx = x - cx, dy = cy - y, r = std::hypot(dx, dy), a = std::atan2(dy, dx);
               return std::abs(r - R) <= half_w && a >= lo && a <= hi;
             });
  const auto [bx, by] = point(a_end, R);
  const double tx = std::sin(a_end), ty = std::cos(a_end);   // clockwise tangent in picture coordinates
  const double nx = std::cos(a_end), ny = -std::sin(a_end);  // radial, outwards
  const double px[3] = {bx + tx * head_len, bx + nx * 0.5 * head_w, bx - nx * 0.5 * head_w};
  const double py[3] = {by + ty * head_len, by + ny * 0.5 * head_w, by - ny * 0.5 * head_w};
  const auto edge = [&](int i, double x, double y) {
    const int j = (i + 1) % 3;
    return (px[j] - px[i]) * (y - py[i]) - (py[j] - py[i]) * (x - px[i]);
  };
  fill_shape(im, *std::min_element(px, px + 3) - 1, *std::min_element(py, py + 3) - 1, *std::max_element(px, px + 3) + 1,
             *std::max_element(py, py + 3) + 1, palette::kText, [&](double x, double y) {
               const double e0 = edge(0, x, y), e1 = edge(1, x, y), e2 = edge(2, x, y);
               return (e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0);
             });
  const auto [sx, sy] = point(a_from, R);
  const std::string label = "rotation";
  const int tw = text_width_px_at(label, s);
  draw_label(im, std::min(int(std::lround(sx - 0.5 * tw)), im.width - tw - 3 * s), int(std::lround(sy)) - line - 2 * s, label, palette::kText, s);
}

}  // namespace

void draw_annotations(Image& im, const ViewLayout& L, const RenderOptions& opt, double v_max) {
  if (!L.color_bar.empty()) draw_color_bar(im, L, v_max);
  if (!L.species_key.empty()) draw_species_key(im, L);
  if (!L.scale_bar.empty()) draw_scale_bar(im, L);
  if (L.arrow_radius_px > 0) draw_rotation_arrow(im, L);
  if (!opt.caption.empty()) draw_label(im, 3 * L.text_scale, 3 * L.text_scale, opt.caption, palette::kText, L.text_scale);
}

}  // namespace millsim::render
