// write_particles_csv (report/particles_csv.h): the header, one row per particle with its index as id and
// the species code (0 = ball, 1 = coal), the file replaced as a whole, no temporary file left behind.
#include <doctest/doctest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli_helpers.h"
#include "report/particles_csv.h"

using namespace millsim;

namespace {
Particle particle(double x, double y, double z, double r, double m, Species s) {
  Particle p;
  p.position_m = {x, y, z};
  p.radius_m = r;
  p.mass_kg = m;
  p.species = s;
  return p;
}
}  // namespace

TEST_CASE("particles.csv: header, then id,species,x,y,z,radius,mass per particle" * doctest::test_suite("report")) {
  const std::string dir = millsim::test::temp_dir("particles_csv");
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/particles.csv";
  write_particles_csv(path, {particle(0.01, -0.25, -1.5, 0.025, 0.5, Species::Ball), particle(-0.02, 0.125, -0.75, 0.008, 0.002, Species::Coal)});
  CHECK(millsim::test::slurp(path) ==
        "id,species,x_m,y_m,z_m,radius_m,mass_kg\n"
        "0,0,0.01,-0.25,-1.5,0.025,0.5\n"
        "1,1,-0.02,0.125,-0.75,0.008,0.002\n");
  // Written again with no particles: the header alone replaces the file, and only the file is left.
  write_particles_csv(path, {});
  CHECK(millsim::test::slurp(path) == "id,species,x_m,y_m,z_m,radius_m,mass_kg\n");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.path().filename() == "particles.csv" ? 1 : 100;
  CHECK(files == 1);
  std::filesystem::remove_all(dir);
}
