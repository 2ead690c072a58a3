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

  /// The automatic time step: bullet_automatic_dt_s (scene/automatic_values.h) of the charge's smallest ball
  /// and coal radii. s
  static double auto_dt(const Scene& scene, const Charge& charge);
  /// The time step the engine runs with, and in `rule` how it was chosen: the scene's engine.dt_s, or
  /// auto_dt when that is 0. Bullet refuses no step. s
  static double checked_dt(const Scene& scene, const Charge& charge, std::string* rule = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace millsim
