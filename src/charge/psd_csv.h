// PsdCsv: the size distribution of a built charge, DIR/psd.csv (`millsim run --out DIR`, `millsim charge --out
// DIR`): one row per size class of each species, with the scene's target and what the builder made
// (docs/size_distributions.md, docs/outputs.md).
#pragma once

#include <string>

#include "charge/charge.h"

namespace millsim {

/// Writes the charge's size classes to `path` atomically.
void write_psd_csv(const std::string& path, const ChargeReport& report);

/// The mass-median diameter of the charge's particles of `species` (half their mass in smaller ones, the
/// cumulative mass interpolated between neighbouring sizes); 0 when it has none. m
double built_d50_m(const Charge& charge, Species species);

}  // namespace millsim
