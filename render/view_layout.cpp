#include "render/view_layout.h"

#include <algorithm>
#include <cmath>

#include "render/text.h"

namespace millsim::render {

double drum_outer_radius_m(const DrumGeometry& g) {
  double r = std::max(g.radius_m, g.shell_corner_radius_m());
  // A box's far corners are at (centre + half radial) out and half tangential aside.
  for (const auto* boxes : {&g.staves, &g.lifters})
    for (const DrumBox& b : *boxes) r = std::max(r, std::hypot(b.center_radius_m + b.half_radial_m, b.half_tangential_m));
  return r;
}

ViewLayout make_view_layout(const DrumGeometry& g, int w, int h, const RenderOptions& o) {
  ViewLayout L;
  L.width_px = w;
  L.height_px = h;
  // Text grows with the picture: font scale 2 at 720 px height, at least 1.
  L.text_scale = std::max(1, int(std::lround(h / 360.0)));
  const int pad = 3 * L.text_scale;
  // Caption band across the top.
  int top = 0;
  if (!o.caption.empty()) {
    L.caption = {0, 0, w, text_line_height_px(L.text_scale) + 2 * pad};
    top = L.caption.y1;
  }
  // Room at the right for the colour bar and its labels ("12.3 m/s"), kept free on both sides so the
  // drum stays centred.
  int reserve = 0;
  const int bar_w = std::max(6, w / 64);
  const int label_w = text_width_px_at("00.0 m/s", L.text_scale);
  if (o.color == ColorMode::Speed) reserve = bar_w + label_w + 4 * pad;
  // Scale: the drum plus 2 % fits the free height and the width between the reserves.
  const double r_fit = 1.02 * drum_outer_radius_m(g);
  const double avail_h = std::max(1, h - top), avail_w = std::max(1, w - 2 * reserve);
  L.px_per_m = std::min(avail_h, avail_w) / (2.0 * r_fit);
  L.axis_col = 0.5 * w;
  L.axis_row = top + 0.5 * avail_h;
  // The bar: 60 % of the drum's height, right of the drum, labels right of the bar.
  if (o.color == ColorMode::Speed) {
    const int bar_h = int(std::lround(1.2 * r_fit * L.px_per_m));
    const int x0 = w - reserve + pad;
    const int y0 = int(std::lround(L.axis_row - 0.5 * bar_h));
    L.color_bar = {x0, y0, x0 + bar_w, y0 + bar_h};
  }
  const int line = text_line_height_px(L.text_scale);
  // Species key: two rows (steel ball, coal) of a swatch one line high and its label, top left.
  if (o.species_key && o.color == ColorMode::Species) {
    const int kw = line + pad + std::max(text_width_px_at("steel ball", L.text_scale), text_width_px_at("coal", L.text_scale));
    L.species_key = {2 * pad, top + 2 * pad, 2 * pad + kw, top + 2 * pad + 2 * line + pad};
  }
  // Scale bar: bottom left, as long as the scale says, a third of a line thick; its label above it.
  if (o.scale_bar_m > 0) {
    const int len = int(std::lround(o.scale_bar_m * L.px_per_m)), thick = std::max(2, line / 4);
    if (len >= 4 && len < w - 4 * pad) {
      L.scale_bar = {2 * pad, h - 2 * pad - thick, 2 * pad + len, h - 2 * pad};
      L.scale_bar_m = o.scale_bar_m;
    }
  }
  // Rotation arrow: an arc outside the drum in the right margin, from 35 deg above the axis's level to
  // 35 deg below it, when the margin (left of any colour bar) holds it and its label.
  if (o.rotation_arrow) {
    const double r_out = drum_outer_radius_m(g) * L.px_per_m;
    const double right = o.color == ColorMode::Speed ? L.color_bar.x0 - 2 * pad : w - 2 * pad;
    const double r_arrow = r_out + 2.5 * line;
    if (L.axis_col + r_arrow + 0.5 * line < right) {
      L.arrow_radius_px = r_arrow;
      L.arrow_from_deg = 35.0;
      L.arrow_to_deg = -35.0;
    }
  }
  return L;
}

}  // namespace millsim::render
