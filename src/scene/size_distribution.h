// Particle size distributions: a cumulative size table (how sieve analyses and make-up charges are written)
// and the Rosin-Rammler law for coal, as size classes the charge builder fills class by class
// (docs/size_distributions.md).
#pragma once

#include <vector>

namespace millsim {

/// One point of a cumulative size table.
struct SizePoint {
  double diameter_m = 0;         ///< particle diameter (a sieve opening). m
  double cum_mass_fraction = 0;  ///< mass fraction of the particles finer than diameter_m. 1
};

/// A cumulative size table: diameters strictly ascending, fractions non-decreasing from 0 at the first point
/// to 1 at the last. Between two points the mass is spread evenly over the diameter (the straight line between
/// them).
using SizeTable = std::vector<SizePoint>;

/// One class of a table: the diameters between two neighbouring points and their share of the mass.
struct SizeClass {
  double diameter_lo_m = 0;  ///< m
  double diameter_hi_m = 0;  ///< m
  double mass_fraction = 0;  ///< 1
};

/// The classes between the table's points, in order (a class of zero mass included).
std::vector<SizeClass> size_classes(const SizeTable& t);

/// The Rosin-Rammler law F(d) = 1 - exp(-(d / d63)^n), cut to [d_min, d_max] and renormalised, as a table of
/// `classes` classes of equal diameter ratio.
SizeTable rosin_rammler_table(double d63_m, double n, double d_min_m, double d_max_m, int classes);

/// A diameter of class c drawn from u in [0, 1): the number density of a class of evenly spread mass,
/// proportional to d^-3 (the inverse of its cumulative count). m
double class_diameter_m(const SizeClass& c, double u);

/// Particles per kilogram of class c at density rho (exact for its d^-3 number density). 1/kg
double class_particles_per_kg(const SizeClass& c, double density_kg_m3);
/// Particles per kilogram of the whole table at density rho (1 / its mean particle mass). 1/kg
double table_particles_per_kg(const SizeTable& t, double density_kg_m3);

/// The diameter at cumulative mass fraction f (0 < f < 1) by the table's straight lines: f = 0.5 is the
/// mass median d50. m
double table_diameter_at_m(const SizeTable& t, double f);

}  // namespace millsim
