// BulletEngine: balls and coal as Bullet rigid spheres in a kinematic rotating drum.
// See shared/design/BULLET-NOTES.md and README "Bullet engine" for the measured facts behind the settings.
#pragma once

#include <memory>

#include "engine/engine.h"

namespace millsim {

class BulletEngine final : public Engine {
 public:
  BulletEngine(const Scene& scene, const Charge& charge);
  ~BulletEngine() override;
  void step() override;
  const Frame& frame() const override;
  EngineInfo info() const override;

  /// The automatic time step: half the smallest radius travelled at the impact speed
  /// sqrt((omega R)^2 + 2 g R) (a fall from the shoulder to the toe), at most 1/400 s: a first-contact
  /// overlap (~ v dt) then stays below half a radius, and 10 mm coal is not pushed through. s
  static double auto_dt(const Scene& scene, const Charge& charge);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace millsim
