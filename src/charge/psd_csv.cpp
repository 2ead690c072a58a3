#include "charge/psd_csv.h"

#include <algorithm>
#include <utility>
#include <vector>

#include "util/output.h"

namespace millsim {

void write_psd_csv(const std::string& path, const ChargeReport& report) {
  AtomicFile f(path);
  f << "species,class,diameter_lo_m,diameter_hi_m,target_mass_fraction,target_mass_kg,built_mass_kg,built_mass_fraction,count,"
       "cum_target_fraction,cum_built_fraction\n";
  for (const auto& [species, classes] : {std::pair{0, &report.ball_classes}, std::pair{1, &report.coal_classes}}) {
    double built = 0;
    for (const SizeClassReport& c : *classes) built += c.built_kg;
    double cum_target = 0, cum_built = 0;
    for (size_t i = 0; i < classes->size(); ++i) {
      const SizeClassReport& c = (*classes)[i];
      const double frac = built > 0 ? c.built_kg / built : 0.0;
      cum_target += c.target_fraction;
      cum_built += frac;
      f << species << "," << i << "," << c.diameter_lo_m << "," << c.diameter_hi_m << "," << c.target_fraction << "," << c.target_kg << ","
        << c.built_kg << "," << frac << "," << c.count << "," << cum_target << "," << cum_built << "\n";
    }
  }
  f.commit();
}

double built_d50_m(const Charge& charge, Species species) {
  std::vector<std::pair<double, double>> dm;  // diameter, mass
  double total = 0;
  for (const Particle& p : charge.particles)
    if (p.species == species) dm.emplace_back(2 * p.radius_m, p.mass_kg), total += p.mass_kg;
  if (dm.empty()) return 0;
  std::sort(dm.begin(), dm.end());
  // Each particle's mass centred on its diameter: the cumulative mass at a particle is the mass below it plus half its own.
  double below = 0, prev_d = dm.front().first, prev_f = 0;
  for (const auto& [d, m] : dm) {
    const double f = (below + 0.5 * m) / total;
    if (f >= 0.5) return f > prev_f && d > prev_d ? prev_d + (0.5 - prev_f) / (f - prev_f) * (d - prev_d) : d;
    below += m, prev_d = d, prev_f = f;
  }
  return dm.back().first;
}

}  // namespace millsim
