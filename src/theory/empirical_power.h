// Empirical ball-mill power models (Bond; Hogg & Fuerstenau): what the theory of the trade predicts for a
// mill, for comparison with the simulated drum power. Pure functions of the scene (no simulation).
#pragma once

#include <string>

#include "scene/scene.h"

namespace millsim {

/// Bond's ball-mill power at the pinion (F. C. Bond, "Crushing and grinding calculations", Brit. Chem.
/// Eng. 6 (1961); in the form of C. A. Rowland & D. M. Kjos, "Rod and ball mills", in Mineral Processing
/// Plant Design, SME 1980, and B. A. Wills, Mineral Processing Technology):
///   kW per tonne of balls = 4.879 D^0.3 (3.2 - 3 Vp) Cs (1 - 0.1 / 2^(9 - 10 Cs)) + Ss
/// D the mill diameter inside the liners (m; here 2R), Vp the fraction of the mill volume the ball bed
/// fills, Cs the fraction of critical speed, Ss = 1.102 (B - 12.5 D) / 50.8 the ball-size factor for
/// D > 3.3 m (B the largest ball, mm; 0 for smaller mills). Multiplied by the ball load in tonnes.
/// This is the wet overflow-mill value; Rowland's dry-grinding factor 1.08 is not applied. The formula is a
/// fit to mills turning below critical speed: at or above it (its last factor turns negative from 1.23 x
/// critical: -7.9 kW at 1.5 x, -1e12 kW at 5 x for the lab mill) and wherever it gives no positive power,
/// it is NaN (null in summary.json), with the reason from bond_power_out_of_range. kW
double bond_power_kW(const Scene& scene);
/// Why bond_power_kW is NaN for this scene ("" when the formula applies).
std::string bond_power_out_of_range(const Scene& scene);
/// Bond's power as a report's table cell: the number through a printf `format` ("%.0f"), or "none" where
/// the formula does not apply (the report states bond_power_out_of_range beside the table; a CSV writes
/// NaN as its other missing values).
std::string bond_power_cell(const Scene& scene, const char* format);

/// Hogg & Fuerstenau's torque-arm model (R. Hogg, D. W. Fuerstenau, "Power relations for tumbling
/// mills", Trans. SME-AIME 252 (1972) 418-423): the charge is a rigid segment whose centre of mass sits
/// at the dynamic angle of repose phi from the vertical, so P = M g r_c omega sin(phi), with
/// r_c = 4 R sin^3(beta) / (3 (2 beta - sin 2 beta)) the centroid distance of the bed segment of
/// half-angle beta. `repose_deg` is the charge's dynamic angle of repose (from the simulation or 35 deg,
/// a typical value); `charge_kg` the mass of balls and coal. kW
double hogg_fuerstenau_power_kW(const Scene& scene, double charge_kg, double bed_area_fraction, double repose_deg);

}  // namespace millsim
