// BulletEngine: balls and coal as Bullet rigid spheres in a kinematic rotating drum.
// See docs/bullet.md and README "The Bullet engine" for the measured facts behind the settings.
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

  /// Largest automatic step. s. The error-against-run-time sweeps put the median detachment angle and
  /// theta_B within 3 deg of a converged reference at 1/1000 s and not at the coarser steps the overlap
  /// rule alone gives: the lab mill (1/500 s: 4.3 and 5.5 deg off its own reference) and the paper's
  /// fill-0 slice (1/668 s: theta_B 5.3 deg off the spring-dashpot engine's converged reference).
  static constexpr double kMaxAutoDt = 1.0 / 1000.0;
  /// The automatic time step: half the smallest radius travelled at the impact speed
  /// sqrt((omega R)^2 + 2 g R) (a fall from the shoulder to the toe), at most kMaxAutoDt: a first-contact
  /// overlap (~ v dt) then stays below half a radius, and 10 mm coal is not pushed through. s
  static double auto_dt(const Scene& scene, const Charge& charge);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace millsim
