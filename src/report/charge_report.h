// Printing what the charge builder made.
#pragma once

#include <iosfwd>

#include "charge/charge.h"

namespace millsim {

/// Prints counts, masses, bulk volumes and the static bed of a built charge.
void print_charge_report(std::ostream& os, const Scene& scene, const ChargeReport& rep);

}  // namespace millsim
