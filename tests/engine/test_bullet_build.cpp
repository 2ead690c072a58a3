// The Bullet millsim links is the one CMake says (cmake/bullet.cmake): the default build, Debian's sources built
// by .ci/build-bullet, is thread-safe, and its task scheduler runs work on more than one thread; the
// -DMILLSIM_BULLET=system build links the Debian package, which is not. (That both give the same state on one
// thread is the bullet_system_build test, ctest -L bullet-system.)
#include <doctest/doctest.h>

#include <LinearMath/btThreads.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "util/build_info.h"

namespace {

/// Records which threads ran a slice of the range.
struct WhoRan final : btIParallelForBody {
  mutable std::mutex m;
  mutable std::set<std::thread::id> threads;
  mutable std::atomic<int> items{0};
  void forLoop(int begin, int end) const override {
    {
      std::lock_guard<std::mutex> g(m);
      threads.insert(std::this_thread::get_id());
    }
    for (int i = begin; i < end; ++i) {
      volatile double x = 0;
      for (int k = 0; k < 100000; ++k) x = x + 1e-9 * k;  // enough work that the pool's threads take slices
      items.fetch_add(1);
    }
  }
};

}  // namespace

TEST_SUITE("bullet") {
  TEST_CASE("the linked Bullet is the build CMake names: thread-safe from source, single-threaded from the package") {
    const std::string build = millsim::bullet_build();
    const bool from_source = build.find("BT_THREADSAFE") != std::string::npos;
    INFO("bullet_build: " << build);
    // btCreateDefaultTaskScheduler is compiled into LinearMath only with BT_THREADSAFE; without it the call
    // returns null. This asks the library itself, not its headers.
    std::unique_ptr<btITaskScheduler> pool(btCreateDefaultTaskScheduler());
    CHECK((pool != nullptr) == from_source);
    if (!pool || std::thread::hardware_concurrency() < 2) return;
    pool->setNumThreads(2);
    btITaskScheduler* before = btGetTaskScheduler();
    btSetTaskScheduler(pool.get());
    WhoRan body;
    btParallelFor(0, 256, 1, body);
    btSetTaskScheduler(before);
    CHECK(body.items.load() == 256);
    CHECK(body.threads.size() == 2);
  }
}
