#include "engine/bullet/bullet_library_globals.h"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

namespace millsim {

BulletLibraryGlobals BulletLibraryGlobals::current() {
  return {gCalculateCombinedFrictionCallback,        gCalculateCombinedRestitutionCallback, gCalculateCombinedRollingFrictionCallback,
          gCalculateCombinedSpinningFrictionCallback, gContactAddedCallback,                 gContactBreakingThreshold,
          gDbvtMargin};
}

BulletLibraryGlobals BulletLibraryGlobals::bullet_defaults() {
  return {&btManifoldResult::calculateCombinedFriction,
          &btManifoldResult::calculateCombinedRestitution,
          &btManifoldResult::calculateCombinedRollingFriction,
          &btManifoldResult::calculateCombinedSpinningFriction,
          nullptr,
          btScalar(0.02),
          btScalar(0.05)};
}

void BulletLibraryGlobals::apply() const {
  gCalculateCombinedFrictionCallback = friction;
  gCalculateCombinedRestitutionCallback = restitution;
  gCalculateCombinedRollingFrictionCallback = rolling;
  gCalculateCombinedSpinningFrictionCallback = spinning;
  gContactAddedCallback = contact_added;
  gContactBreakingThreshold = contact_breaking_threshold;
  gDbvtMargin = dbvt_margin;
}

}  // namespace millsim
