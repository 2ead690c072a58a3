#include "render/color_map.h"

#include <algorithm>
#include <cmath>

namespace millsim::render {

Rgb speed_color(double f) {
  // Five stops of matplotlib's viridis at 0, 1/4, 1/2, 3/4, 1.
  static constexpr double kStops[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  f = std::isfinite(f) ? std::clamp(f, 0.0, 1.0) : 1.0;
  const double s = f * 4.0;
  const int i = std::min(int(s), 3);
  const double w = s - i;
  Rgb c;
  for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>(std::lround(kStops[i][k] + w * (kStops[i + 1][k] - kStops[i][k])));
  return c;
}

}  // namespace millsim::render
