// BulletLibraryGlobals: the settings Bullet keeps in globals of the library rather than in a world — the
// contact breaking threshold, the DBVT margin, the four rules that combine two bodies' friction and
// restitution, and the contact-added callback. A value of this struct is one such set: an engine holds its
// own and applies it when it builds, restores and steps, so engines of one process never share settings; a
// test of raw Bullet worlds applies Bullet's defaults and puts back what it found.
#pragma once

#include <BulletCollision/CollisionDispatch/btManifoldResult.h>

namespace millsim {

struct BulletLibraryGlobals {
  CalculateCombinedCallback friction = nullptr;     // combines two bodies' friction
  CalculateCombinedCallback restitution = nullptr;  // combines two bodies' restitution
  CalculateCombinedCallback rolling = nullptr;      // combines two bodies' rolling friction
  CalculateCombinedCallback spinning = nullptr;     // combines two bodies' spinning friction
  ContactAddedCallback contact_added = nullptr;     // called for every new contact point (nullptr: none)
  btScalar contact_breaking_threshold = 0;          // gContactBreakingThreshold. m
  btScalar dbvt_margin = 0;                         // gDbvtMargin. m

  /// What Bullet's globals hold now.
  static BulletLibraryGlobals current();
  /// Bullet 3.24's own values: the products of the bodies' coefficients, no callback, 0.02 m and 0.05 m.
  static BulletLibraryGlobals bullet_defaults();
  /// Makes these Bullet's globals.
  void apply() const;
};

}  // namespace millsim
