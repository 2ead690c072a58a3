#include "util/build_info.h"

#include <LinearMath/btScalar.h>
#include <unistd.h>

namespace millsim {

std::string build_compiler() {
#if defined(__clang__)
  return std::string("clang++ ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("g++ ") + __VERSION__;
#else
  return "unknown compiler";
#endif
}

std::string bullet_version() {
  const int v = btGetVersion();
  return std::to_string(v / 100) + "." + std::to_string(v % 100);
}

std::string bullet_build() { return MILLSIM_BULLET_BUILD; }

std::string host_name() {
  char h[256] = {0};
  if (gethostname(h, sizeof h - 1) != 0) return "unknown";
  return h;
}

}  // namespace millsim
