#include "report/charge_report.h"

#include <cstdio>
#include <ostream>

namespace millsim {

void print_charge_report(std::ostream& os, const Scene& s, const ChargeReport& r) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "charge of a %.3f m slice of the %.2f m mill (share %.4f):\n"
                "  balls: %d, mass %.2f kg (target %.2f kg, %+.2f %%), mean diameter %.4f m, bulk volume %.4f m^3\n",
                s.run.slice_length_m, s.mill.length_m, s.run.slice_length_m / s.mill.length_m, r.balls, r.ball_mass_kg, r.ball_target_kg,
                100 * (r.ball_mass_kg / r.ball_target_kg - 1), r.ball_diameter_mean_m, r.ball_bulk_m3);
  os << buf;
  if (s.coal.present) {
    std::snprintf(buf, sizeof buf, "  coal: %d particles of r = %.4f m, mass %.2f kg (target %.2f kg), bulk volume %.4f m^3\n", r.coal,
                  s.coal.radius_m, r.coal_mass_kg, r.coal_target_kg, r.coal_bulk_m3);
    os << buf;
    if (s.coal.placement == CoalPlacement::Premixed) {
      std::snprintf(buf, sizeof buf, "  premixed: the coal in the gaps of the ball lattice, spread %.2f x\n", r.ball_spread);
      os << buf;
    }
  } else {
    os << "  coal: none (the scene has no [charge.coal] section)\n";
  }
  std::snprintf(buf, sizeof buf,
                "  static bed (full mill, fill %.1f %%): %.1f %% of the cross-section, height CH = %.3f m, surface z = %.3f m\n"
                "  loose initial packing reaches z = %.3f m; it settles for %.2f s before the drum turns\n",
                100 * (s.coal.present ? s.coal.fill_fraction : 0.0), 100 * r.bed.area_fraction, r.bed.height_m, r.bed.surface_z_m, r.initial_top_z_m,
                s.run.settle_s);
  os << buf;
}

}  // namespace millsim
