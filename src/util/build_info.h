// What a run's manifest.json records about the program that made it: the git commit it was built from
// (generated at build time by cmake/build_info.cmake; "-dirty" when tracked files had changes), the
// compiler, Bullet's version and the host.
#pragma once

#include <string>

namespace millsim {

/// Commit hash of the source tree at build time, "-dirty" appended for uncommitted changes.
const char* build_git_commit();
/// The compiler and its version, e.g. "g++ 12.2.0".
std::string build_compiler();
/// Bullet's version as its headers give it, e.g. "3.24".
std::string bullet_version();
/// Which Bullet was linked and how it was built (CMake's MILLSIM_BULLET: Debian's sources built with BT_THREADSAFE,
/// or the libbullet-dev package), e.g. "Debian 3.24+dfsg-2 from source, BT_THREADSAFE, float".
std::string bullet_build();
/// This machine's host name.
std::string host_name();

}  // namespace millsim
