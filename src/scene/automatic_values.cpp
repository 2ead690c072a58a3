#include "scene/automatic_values.h"

#include <algorithm>
#include <cmath>

namespace millsim {

double bullet_automatic_dt_s(const Scene& s, double r_ball_min_m, double r_coal_min_m) {
  if (std::isinf(r_ball_min_m) && std::isinf(r_coal_min_m)) r_ball_min_m = 0.5 * s.balls.smallest_diameter_m();  // an empty charge
  const double v_shell = s.mill.speed_rad_s * s.mill.radius_m;
  const double v_impact = std::sqrt(v_shell * v_shell + 2 * s.run.gravity_m_s2 * s.mill.radius_m);
  return std::min({kBulletMaxAutomaticDt_s, 0.5 * r_ball_min_m / v_impact, s.engine.bullet.coal_step_fraction * r_coal_min_m / v_impact});
}

const char* const kBulletAutomaticDtRule =
    "min(1/500 s, 0.5 r_ball_min / v, engine.bullet.coal_step_fraction r_coal_min / v), v = sqrt((omega R)^2 + 2 g R)";

int bullet_solver_iterations(const BulletSettings& b, bool charge_has_coal) {
  return b.solver_iterations > 0 ? b.solver_iterations : (charge_has_coal ? 20 : 10);
}

double dem_stable_dt_s(const DemSettings& d, double shortest_contact_s) { return d.dt_fraction * shortest_contact_s; }

int dem_threads(const DemSettings& d, int available_threads) { return d.threads > 0 ? d.threads : available_threads; }
int bullet_threads(const BulletSettings& b, int available_threads) {
  return std::max(1, std::min(b.threads > 0 ? b.threads : available_threads, b.solver_domains));
}

double dem_skin_m(const DemSettings& d, double r_min_m, double r_max_m) {
  return d.skin_m > 0 ? d.skin_m : (r_max_m <= 2 * r_min_m ? 1.0 : 0.5) * r_min_m;
}

double liggghts_skin_m(const Scene& s, double r_min_m) {
  const double r_mean = 0.25 * (s.balls.smallest_diameter_m() + s.balls.largest_diameter_m());
  return s.engine.dem.skin_m > 0 ? s.engine.dem.skin_m : 0.25 * (std::isinf(r_min_m) ? r_mean : r_min_m);
}

bool dem_vector_kernel(const DemSettings& d, bool cpu_has_avx2) { return d.kernel == DemKernel::Auto && cpu_has_avx2; }

double shell_thickness_m(const Scene& s) { return s.mill.shell.thickness_m > 0 ? s.mill.shell.thickness_m : 0.01 * 2 * s.mill.radius_m; }

}  // namespace millsim
