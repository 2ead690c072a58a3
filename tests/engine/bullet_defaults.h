// BulletDefaults: Bullet's own combination rules, contact threshold and AABB margin for a test's raw Bullet
// world while it lives, whatever an engine built earlier in the process left in Bullet's globals (millsim's
// rules read a material table that a raw world's bodies lack).
#pragma once

#include "engine/bullet/bullet_library_globals.h"

namespace millsim::test {

struct BulletDefaults {
  BulletLibraryGlobals found = BulletLibraryGlobals::current();
  BulletDefaults() { BulletLibraryGlobals::bullet_defaults().apply(); }
  ~BulletDefaults() { found.apply(); }
};

}  // namespace millsim::test
