#include "engine/engine.h"

#include <cmath>
#include <stdexcept>

#include "engine/bullet/bullet_engine.h"
#include "engine/dem/dem_engine.h"
#include "util/error.h"

namespace millsim {

void Engine::save_state(StateWriter&) const { throw std::logic_error("engine " + info().name + " cannot write checkpoints"); }
void Engine::restore_state(StateReader&) { throw std::logic_error("engine " + info().name + " cannot restore checkpoints"); }

void save_frame(StateWriter& w, const Frame& f) {
  if (f.current != FrameParts::all) throw std::logic_error("save_frame: the frame's particles are stale (Engine::complete_frame first)");
  w.put("frame.step", f.step);
  w.put("frame.time_s", f.time_s);
  w.put("frame.dt_s", f.dt_s);
  w.put("frame.drum_angle_rad", f.drum_angle_rad);
  w.put("frame.drum_speed_rad_s", f.drum_speed_rad_s);
  w.put("frame.drum_torque_Nm", f.drum_torque_Nm);
  w.put("frame.position_m", f.position_m);
  w.put("frame.velocity_m_s", f.velocity_m_s);
  w.put("frame.omega_rad_s", f.omega_rad_s);
  w.put("frame.contacts", f.contacts);
  w.put("frame.ball_wall_contacts", f.ball_wall_contacts);
  w.put("frame.wall_contacts", f.wall_contacts);
  w.put("frame.max_overlap_m", f.max_overlap_m);
  w.put("frame.max_overlap_rel", f.max_overlap_rel);
  w.put("frame.max_overlap_particle", f.max_overlap_particle);
}

void restore_frame(StateReader& r, Frame& f) {
  const auto n = static_cast<long long>(f.size());
  f.current = FrameParts::all;
  r.get("frame.step", f.step);
  r.get("frame.time_s", f.time_s);
  r.get("frame.dt_s", f.dt_s);
  r.get("frame.drum_angle_rad", f.drum_angle_rad);
  r.get("frame.drum_speed_rad_s", f.drum_speed_rad_s);
  r.get("frame.drum_torque_Nm", f.drum_torque_Nm);
  r.get("frame.position_m", f.position_m, n);
  r.get("frame.velocity_m_s", f.velocity_m_s, n);
  r.get("frame.omega_rad_s", f.omega_rad_s, n);
  r.get("frame.contacts", f.contacts, n);
  r.get("frame.ball_wall_contacts", f.ball_wall_contacts, n);
  r.get("frame.wall_contacts", f.wall_contacts);
  for (const WallContact& c : f.wall_contacts)
    if (c.particle < 0 || c.particle >= n) r.fail("frame.wall_contacts", "a contact names particle " + std::to_string(c.particle));
  r.get("frame.max_overlap_m", f.max_overlap_m);
  r.get("frame.max_overlap_rel", f.max_overlap_rel);
  r.get("frame.max_overlap_particle", f.max_overlap_particle);
  if (!std::isfinite(f.time_s) || !std::isfinite(f.drum_angle_rad) || !(f.dt_s > 0)) r.fail("frame.time_s", "time, step or drum angle not finite");
  for (long long i = 0; i < n; ++i)
    if (!f.position_m[i].allFinite() || !f.velocity_m_s[i].allFinite() || !f.omega_rad_s[i].allFinite())
      r.fail("frame.position_m", "particle " + std::to_string(i) + " is not finite");
}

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

void start_frame_clock(Frame& f, const Scene& s, const Charge& c) {
  f.time_s = c.start_time_s(s);
  f.drum_angle_rad = c.start_drum_angle_rad();
  // A continued turning charge starts at its speed; otherwise the first step sets it (goldens rest on 0 here).
  f.drum_speed_rad_s = c.turning ? s.drum_speed_at(c.turning->time_s) : 0.0;
}

double advance_drum(Frame& f, const Scene& s, double dt) {
  const double w = s.drum_speed_at(f.time_s + 0.5 * dt);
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
