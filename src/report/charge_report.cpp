#include "report/charge_report.h"

#include <cstdio>
#include <ostream>

namespace millsim {

namespace {

/// A species' size classes, target and built share of its mass, when it has more than one.
void print_classes(std::ostream& os, const char* species, const std::vector<SizeClassReport>& classes) {
  if (classes.size() < 2) return;
  double built = 0;
  for (const auto& c : classes) built += c.built_kg;
  os << "  " << species << " size classes (psd.csv): diameter, share of the mass targeted -> built, particles\n";
  char buf[160];
  for (const auto& c : classes) {
    std::snprintf(buf, sizeof buf, "    %.4f-%.4f m  %5.1f %% -> %5.1f %%  %ld\n", c.diameter_lo_m, c.diameter_hi_m, 100 * c.target_fraction,
                  built > 0 ? 100 * c.built_kg / built : 0.0, c.count);
    os << buf;
  }
}

}  // namespace

void print_charge_report(std::ostream& os, const Scene& s, const ChargeReport& r) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "charge of a %.3f m slice of the %.2f m mill (share %.4f):\n"
                "  balls: %d, mass %.2f kg (target %.2f kg, %+.2f %%), mean diameter %.4f m, bulk volume %.4f m^3\n",
                s.run.slice_length_m, s.mill.length_m, s.run.slice_length_m / s.mill.length_m, r.balls, r.ball_mass_kg, r.ball_target_kg,
                100 * (r.ball_mass_kg / r.ball_target_kg - 1), r.ball_diameter_mean_m, r.ball_bulk_m3);
  os << buf;
  print_classes(os, "ball", r.ball_classes);
  if (s.coal.present) {
    if (s.coal.sizes().empty())
      std::snprintf(buf, sizeof buf, "  coal: %d particles of r = %.4f m, mass %.2f kg (target %.2f kg), bulk volume %.4f m^3\n", r.coal,
                    s.coal.radius_m, r.coal_mass_kg, r.coal_target_kg, r.coal_bulk_m3);
    else
      std::snprintf(buf, sizeof buf, "  coal: %d particles of d = %.4f to %.4f m, mass %.2f kg (target %.2f kg), bulk volume %.4f m^3\n", r.coal,
                    s.coal.smallest_diameter_m(), s.coal.largest_diameter_m(), r.coal_mass_kg, r.coal_target_kg, r.coal_bulk_m3);
    os << buf;
    print_classes(os, "coal", r.coal_classes);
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
