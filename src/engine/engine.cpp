#include "engine/engine.h"

#include <cmath>

#include "engine/bullet_engine.h"
#include "engine/dem_engine.h"
#include "util/error.h"

namespace millsim {

std::shared_ptr<const ParticleProps> make_props(const Charge& charge) {
  auto p = std::make_shared<ParticleProps>();
  for (const auto& q : charge.particles) {
    p->radius_m.push_back(q.radius_m);
    p->mass_kg.push_back(q.mass_kg);
    p->inertia_kg_m2.push_back(q.inertia_kg_m2 > 0 ? q.inertia_kg_m2 : 0.4 * q.mass_kg * q.radius_m * q.radius_m);
    p->species.push_back(q.species);
    if (q.species == Species::Ball) ++p->balls;
  }
  return p;
}

double drum_speed_at(const Scene& s, double t) {
  if (t < 0) return 0.0;
  if (t < s.run.spinup_s) return s.mill.speed_rad_s * t / s.run.spinup_s;
  return s.mill.speed_rad_s;
}

double advance_drum(Frame& f, const Scene& s, double dt) {
  const double w = drum_speed_at(s, f.time_s + 0.5 * dt);
  f.drum_speed_rad_s = w;
  f.drum_angle_rad += w * dt;
  return w;
}

double physical_speed_bound(const Scene& s) {
  const double v_shell = s.mill.speed_rad_s * s.mill.radius_m;
  return std::sqrt(v_shell * v_shell + 4 * s.run.gravity_m_s2 * s.mill.radius_m);
}

std::unique_ptr<Engine> make_engine(const Scene& scene, const Charge& charge) {
  switch (scene.engine.kind) {
    case EngineKind::Bullet:
      return std::make_unique<BulletEngine>(scene, charge);
    case EngineKind::Dem:
      return std::make_unique<DemEngine>(scene, charge);
  }
  throw InputError("engine.kind: '" + std::string(engine_kind_name(scene.engine.kind)) + "' is not built in this millsim");
}

EngineStep check_engine(const Scene& scene, const Charge& charge) {
  EngineStep st;
  switch (scene.engine.kind) {
    case EngineKind::Bullet:
      st.dt_s = BulletEngine::checked_dt(scene, charge, &st.dt_rule);
      return st;
    case EngineKind::Dem:
      st.dt_s = DemEngine::checked_dt(scene, charge, &st.dt_rule);
      return st;
  }
  throw InputError("engine.kind: '" + std::string(engine_kind_name(scene.engine.kind)) + "' is not built in this millsim");
}

}  // namespace millsim
