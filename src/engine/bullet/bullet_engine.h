// BulletEngine: balls and coal as Bullet rigid spheres in a kinematic rotating drum.
// See docs/bullet.md for the measured facts behind the settings.
#pragma once

#include <memory>
#include <string>

#include "engine/engine.h"

namespace millsim {

class BulletEngine final : public Engine {
 public:
  BulletEngine(const Scene& scene, const Charge& charge);
  ~BulletEngine() override;
  void step() override;
  const Frame& frame() const override;
  EngineInfo info() const override;
  /// Checkpoints carry the frame, every body's pose and velocities and the drum's angle and speed. Not
  /// carried: the contact manifolds with their warm-start impulses and the broadphase's pair cache;
  /// the first step after a restore finds the contacts anew and solves them cold.
  bool checkpointable() const override { return true; }
  void save_state(StateWriter& w) const override;
  void restore_state(StateReader& r) override;
  std::string restore_caveat() const override;

  /// Largest automatic step. s. With the drum's exact velocity (bullet_engine.cpp) the paper's fill-0
  /// slice and the lab mill give the same power, detachment, shoulder and toe from 1/500 to 1/10 000 s and
  /// theta_B within its sampling noise; 1/500 s is the coarsest step of the ladder within the acceptance
  /// of the converged 1/10 000 s reference on both (1/250 s is stopped by the overlap check; the ladder:
  /// docs/bullet.md, "Bullet at any time step").
  static constexpr double kMaxAutoDt = 1.0 / 500.0;
  /// The automatic time step: half the smallest ball radius, and engine.bullet.coal_step_fraction (0.25) of
  /// the smallest coal radius, travelled at the impact speed sqrt((omega R)^2 + 2 g R) (a fall from the
  /// shoulder to the toe), at most kMaxAutoDt: a first-contact overlap (~ v dt) then stays below half a
  /// ball's radius and a quarter of a coal sphere's, and 10 mm coal is not pushed through. s
  static double auto_dt(const Scene& scene, const Charge& charge);
  /// The time step the engine runs with, and in `rule` how it was chosen: the scene's engine.dt_s, or
  /// auto_dt when that is 0. Bullet refuses no step. s
  static double checked_dt(const Scene& scene, const Charge& charge, std::string* rule = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace millsim
