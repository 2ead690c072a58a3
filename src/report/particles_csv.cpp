#include "report/particles_csv.h"

#include "util/output.h"

namespace millsim {

void write_particles_csv(const std::string& path, const std::vector<Particle>& particles) {
  AtomicFile f(path);
  f << "id,species,x_m,y_m,z_m,radius_m,mass_kg\n";
  for (size_t i = 0; i < particles.size(); ++i) {
    const auto& p = particles[i];
    f << i << "," << int(p.species) << "," << p.position_m.x() << "," << p.position_m.y() << "," << p.position_m.z() << "," << p.radius_m << ","
      << p.mass_kg << "\n";
  }
  f.commit();
}

}  // namespace millsim
