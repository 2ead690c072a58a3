#include "render/render_options.h"

#include <cmath>
#include <cstdio>

#include "util/error.h"

namespace millsim::render {

ColorMode parse_color_mode(const std::string& text, const std::string& where) {
  if (const auto c = enum_from_name<ColorMode>(text)) return *c;
  throw InputError(where + ": '" + text + "' is not allowed; allowed: species, speed");
}

double speed_scale_m_s(const Scene& s) {
  const double v_shell = s.mill.speed_rad_s * s.mill.radius_m;
  return std::sqrt(v_shell * v_shell + 2.0 * s.run.gravity_m_s2 * s.mill.radius_m);
}

double nice_scale_bar_m(double radius_m) {
  const double target = 0.3 * radius_m;
  if (!(target > 0) || !std::isfinite(target)) return 0.0;
  const double decade = std::pow(10.0, std::floor(std::log10(target) + 1e-9));
  for (double m : {5.0, 2.0, 1.0})
    if (m * decade <= target * (1 + 1e-9)) return m * decade;
  return decade;
}

RenderOptions options_from_scene(const Scene& s) {
  RenderOptions o;
  o.color = s.outputs.snapshots.color;
  o.slab_m = s.outputs.snapshots.slab_m;
  o.speed_max_m_s = speed_scale_m_s(s);
  return o;
}

std::string caption_text(const Scene& s, const std::string& engine, double time_s) {
  char fill[64], t[64];
  if (s.coal.present)
    std::snprintf(fill, sizeof fill, "fill %.4g %%", 100.0 * s.coal.fill_fraction);
  else
    std::snprintf(fill, sizeof fill, "balls only");
  std::snprintf(t, sizeof t, "t = %.3f s%s", time_s, time_s < 0 ? " (settling)" : "");
  const std::string title = s.title.empty() ? s.name : s.title;
  return title + " | " + fill + " | " + (engine.empty() ? "engine ?" : engine) + " | " + t;
}

}  // namespace millsim::render
