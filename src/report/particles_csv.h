// ParticlesCsv: the particles of a built charge as `millsim charge --out DIR` writes them, DIR/particles.csv:
// id,species,x_m,y_m,z_m,radius_m,mass_kg. Species as the codes of the .msf frames and the VTK files
// (0 = ball, 1 = coal), so that one mapping serves them all; id = the particle's index in a run's frames
// (docs/outputs.md).
#pragma once

#include <string>
#include <vector>

#include "charge/charge.h"

namespace millsim {

/// Writes `particles` to `path` atomically (under a temporary name, renamed when complete).
void write_particles_csv(const std::string& path, const std::vector<Particle>& particles);

}  // namespace millsim
