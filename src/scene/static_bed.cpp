#include "scene/static_bed.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "scene/scene.h"

namespace millsim {

double segment_area(double R, double h) {
  h = std::clamp(h, 0.0, 2.0 * R);
  const double d = R - h;  // distance of the chord from the centre (negative above it)
  return R * R * std::acos(d / R) - d * std::sqrt(std::max(0.0, R * R - d * d));
}

double segment_height(double R, double area) {
  const double full = std::numbers::pi * R * R;
  area = std::clamp(area, 0.0, full);
  double lo = 0.0, hi = 2.0 * R;
  // The segment area is monotonic in h; 200 halvings reach round-off.
  for (int i = 0; i < 200 && hi - lo > 1e-15 * R; ++i) {
    const double mid = 0.5 * (lo + hi);
    (segment_area(R, mid) < area ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

StaticBed static_bed(double R, double L, double ball_bulk, double coal_bulk) {
  StaticBed b;
  b.mill_volume_m3 = std::numbers::pi * R * R * L;
  b.ball_bulk_m3 = ball_bulk;
  b.coal_bulk_m3 = coal_bulk;
  b.area_m2 = (ball_bulk + coal_bulk) / L;
  b.area_fraction = b.area_m2 / (std::numbers::pi * R * R);
  b.height_m = segment_height(R, b.area_m2);
  b.surface_z_m = b.height_m - R;
  return b;
}

StaticBed static_bed_at_fill(const Scene& s, double fill) {
  const double v_mill = s.mill.volume_m3();
  const double v_ball = s.balls.bulk_volume_m3();
  return static_bed(s.mill.radius_m, s.mill.length_m, v_ball, fill * (v_mill - v_ball));
}

double max_fill_below_axis(const Scene& s) {
  const double v_mill = s.mill.volume_m3();
  const double v_ball = s.balls.bulk_volume_m3();
  return (0.5 * v_mill - v_ball) / (v_mill - v_ball);
}

}  // namespace millsim
