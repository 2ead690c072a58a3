// Helpers for engine tests: tiny scenes and hand-placed particles, stepping, and measuring collisions.
#pragma once

#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "charge/charge.h"
#include "engine/engine.h"
#include "run/runner.h"
#include "scene/scene.h"
#include "scene/scene_loader.h"

namespace millsim::test {

/// A drum of radius 0.5 m with no lifters, drum at rest for `settle_s`, no gravity unless set.
/// The lab mill, settled 0.4 s and turned 1 s (0.5 s of start-up), no tracker or profile, with `extra`
/// scene overrides after these (the engine is the scene's, Bullet, unless they say otherwise).
inline Scene lab_short(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = {"run.settle_s=0.4", "run.duration_s=1.0", "run.startup_s=0.5", "outputs.tracker=false", "outputs.profile=false"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", sets);
}

inline Scene collision_scene(EngineKind kind, double restitution, double friction = 0.0, double gravity = 0.0) {
  Scene s = default_scene();
  s.name = "collision";
  s.mill.radius_m = 0.5;
  s.mill.length_m = 1.0;
  s.mill.speed_rad_s = 1.0;
  s.mill.shell_staves = 36;
  s.mill.stave_thickness_m = 0.05;
  s.balls.load_kg = 1.0;
  s.run.slice_length_m = 0.4;
  s.run.settle_s = 10.0;
  s.run.duration_s = 0.0;
  s.run.startup_s = 0.0;
  s.run.gravity_m_s2 = gravity;
  for (auto& p : s.contact.pairs) p = PairCoefficients{friction, restitution, 0.0};
  s.engine.kind = kind;
  return s;
}

inline Particle ball(const Eigen::Vector3d& x, double r, double m, const Eigen::Vector3d& v = Eigen::Vector3d::Zero()) {
  Particle p;
  p.position_m = x;
  p.radius_m = r;
  p.mass_kg = m;
  p.species = Species::Ball;
  p.velocity_m_s = v;
  return p;
}

inline Charge charge_of(std::vector<Particle> ps) {
  Charge c;
  c.particles = std::move(ps);
  for (const auto& p : c.particles) (p.species == Species::Ball ? c.report.balls : c.report.coal)++;
  return c;
}

/// Steps until `done(frame)` or max_steps; returns the steps taken.
inline int step_until(Engine& e, const std::function<bool(const Frame&)>& done, int max_steps) {
  int n = 0;
  while (n < max_steps && !done(e.frame())) {
    e.step();
    ++n;
  }
  return n;
}

/// Head-on collision of two balls along y at closing speed v; returns the measured restitution and
/// the number of steps the pair was in contact.
struct Collision {
  double restitution = 0;
  int contact_steps = 0;
  double contact_time_s = 0;
};

/// `gap` sets where in a step the contact begins (the first-contact overlap); an exact multiple of
/// v dt would put it exactly on Bullet's split threshold, a phase that real collisions never hit.
inline Collision two_ball_collision(const Scene& s, double v, double mass_ratio, double r = 0.025, double m1 = 0.5, double gap = 0.0107) {
  const double m2 = m1 * mass_ratio;
  // Equal and opposite momenta so the pair's centre of mass stays at the drum centre.
  const double v1 = v * m2 / (m1 + m2), v2 = -v * m1 / (m1 + m2);
  Charge c = charge_of({ball({0, -r - gap, 0}, r, m1, {0, v1, 0}), ball({0, r + gap, 0}, r, m2, {0, v2, 0})});
  auto e = make_engine(s, c);
  Collision out;
  bool touched = false;
  int steps = 0;
  while (steps < 200000) {
    e->step();
    ++steps;
    const Frame& f = e->frame();
    const double d = (f.position_m[1] - f.position_m[0]).norm();
    const bool touching = d <= 2 * r || f.contacts[0] > 0;
    if (touching) {
      touched = true;
      ++out.contact_steps;
    }
    const double rel = f.velocity_m_s[1].y() - f.velocity_m_s[0].y();
    if (touched && !touching && rel > 0 && d > 2 * r + 1e-4) {
      out.restitution = rel / v;
      break;
    }
  }
  out.contact_time_s = out.contact_steps * e->info().dt_s;
  return out;
}

/// A ball moving at speed v straight down onto the flat stave at the bottom of the drum; returns e.
inline Collision wall_drop(const Scene& s, double v, double r = 0.025, double m = 0.5, double gap = 0.0107) {
  const double R = s.mill.radius_m;
  Charge c = charge_of({ball({0, 0, -R + r + gap}, r, m, {0, 0, -v})});
  auto e = make_engine(s, c);
  Collision out;
  bool touched = false;
  for (int steps = 0; steps < 200000; ++steps) {
    e->step();
    const Frame& f = e->frame();
    const double gap = f.position_m[0].z() - (-R + r);
    const bool touching = gap <= 0 || f.contacts[0] > 0;
    if (touching) {
      touched = true;
      ++out.contact_steps;
    }
    if (touched && !touching && gap > 1e-4) {
      out.restitution = f.velocity_m_s[0].z() / v;
      break;
    }
  }
  out.contact_time_s = out.contact_steps * e->info().dt_s;
  return out;
}

/// Where the theory's ball of radius r, locked to the liner, leaves it: theta_G = 180 - alpha from the bottom
/// point C in the rotation direction, cos(alpha) = omega^2 (R - r) / g. deg
inline double theory_detachment_deg(const Scene& s, double r) {
  const double R = s.mill.radius_m, w = s.mill.speed_rad_s, g = s.run.gravity_m_s2;
  return 180.0 - std::acos(w * w * (R - r) / g) * 180.0 / std::numbers::pi;
}

/// Runs a scene holding one ball of radius `r` locked to a smooth liner and checks, for either engine, that
/// it leaves the shell where the theory says: at least three flights, the median detachment within 2 deg of
/// theory_detachment_deg, and their IQR below `iqr_limit_deg`. `label` heads the report line.
inline void check_single_ball_detachment(const Scene& s, double r, double iqr_limit_deg, const std::string& label) {
  const RunOutcome out = run_scene(s, RunOptions{});
  const Measurements& j = out.summary;
  REQUIRE(j.count("balls") == 1);
  REQUIRE_FALSE(out.failed);
  const double expected = theory_detachment_deg(s, r);
  INFO(label << ": flights " << j.number("flights") << ", detachment median " << j.number("detach_theta_median_deg") << " deg (IQR "
             << j.number("detach_theta_iqr_deg") << "), theory " << expected << " deg");
  MESSAGE(label << ": detachment " << j.number("detach_theta_median_deg") << " deg over " << j.number("flights") << " flights; theory " << expected);
  REQUIRE(j.count("flights") >= 3);
  CHECK(std::abs(j.number("detach_theta_median_deg") - expected) < 2.0);
  CHECK(j.number("detach_theta_iqr_deg") < iqr_limit_deg);
}

}  // namespace millsim::test
