// The work a scene implies, estimated from its numbers before anything is built: how many particles the
// charge builder will make, how many lattice sites its loose initial packing scans, and the memory the
// engine will take. validate_scene() refuses a scene above run.max_particles with these figures, so a
// ball size or mill size that implies billions of particles is a message, not a bad_alloc after minutes.
#pragma once

#include "scene/scene.h"

namespace millsim {

struct SceneSize {
  double balls = 0;          ///< balls in the slice (the builder's count to within rounding)
  double coal = 0;           ///< coal particles in the slice
  double lattice_sites = 0;  ///< sites the builder's FCC lattices scan (balls' and coal's, rejected ones included)
  double particles() const { return balls + coal; }
  /// Memory of a run of this size with the scene's engine, from the bench table (docs/benchmark.md):
  /// ~10 kB per particle for Bullet, ~1.3 kB for the DEM, 24 bytes per lattice site, 60 MB of base. bytes
  double memory_bytes(EngineKind engine) const;
};

/// The estimate for a scene whose values have passed their own range checks.
SceneSize estimate_scene_size(const Scene& s);

/// Lattice sites a loose FCC packing of spheres of radius r_max (site spacing 2.02 r_max + 0.1 mm, as
/// build_charge) scans in a free circle of radius free_r and a slice of half length half_x.
double lattice_scan_count(double r_max, double free_r, double half_x);

}  // namespace millsim
