#include "theory/empirical_power.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "scene/static_bed.h"
#include "util/format.h"

namespace millsim {

namespace {

/// Bond's formula in kW per tonne of balls (see the header).
double bond_kw_per_t(const Scene& s) {
  const double D = 2 * s.mill.radius_m;
  const double Vp = s.balls.bulk_volume_m3() / s.mill.volume_m3();
  const double Cs = s.speed_fraction_critical();
  const double B_mm = 1000 * s.balls.largest_diameter_m();
  const double Ss = D > 3.3 ? 1.102 * (B_mm - 12.5 * D) / 50.8 : 0.0;
  return 4.879 * std::pow(D, 0.3) * (3.2 - 3 * Vp) * Cs * (1 - 0.1 / std::pow(2.0, 9 - 10 * Cs)) + Ss;
}

}  // namespace

std::string bond_power_out_of_range(const Scene& s) {
  const double Cs = s.speed_fraction_critical();
  if (!(Cs > 0 && Cs < 1))
    return "Bond's formula holds below critical speed; this drum turns at " + format_significant(Cs, 3) + " of critical";
  if (!(bond_kw_per_t(s) > 0)) return "Bond's formula gives no positive power for this mill (its ball-size term for D > 3.3 m)";
  return "";
}

double bond_power_kW(const Scene& s) {
  if (!bond_power_out_of_range(s).empty()) return std::numeric_limits<double>::quiet_NaN();
  return bond_kw_per_t(s) * s.balls.load_kg / 1000.0;
}

std::string bond_power_cell(const Scene& s, const char* format) { return format_number(format, bond_power_kW(s), "none"); }

double hogg_fuerstenau_power_kW(const Scene& s, double charge_kg, double bed_area_fraction, double repose_deg) {
  const double R = s.mill.radius_m;
  const double area = bed_area_fraction * std::numbers::pi * R * R;
  const double h = segment_height(R, area);
  const double beta = std::acos((R - h) / R);  // half-angle of the segment
  const double rc = 4 * R * std::pow(std::sin(beta), 3) / (3 * (2 * beta - std::sin(2 * beta)));
  const double phi = repose_deg * std::numbers::pi / 180;
  return charge_kg * s.run.gravity_m_s2 * rc * s.mill.speed_rad_s * std::sin(phi) / 1000.0;
}

}  // namespace millsim
