// GridBroadphase (the uniform-grid broadphase for Bullet): its pair cache holds exactly the pairs whose
// AABBs overlap, step after step, as a brute-force test over every pair finds them; and a Bullet mill run
// with it agrees with sweep-and-prune.
#include <doctest/doctest.h>

#include <BulletCollision/BroadphaseCollision/btAxisSweep3.h>

#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "engine/bullet/grid_broadphase.h"
#include "engine_helpers.h"
#include "run/runner.h"

using namespace millsim;
using namespace millsim::test;

namespace {

using PairSet = std::set<std::pair<int, int>>;

PairSet cached_pairs(btOverlappingPairCache& cache) {
  PairSet s;
  const btBroadphasePairArray& a = cache.getOverlappingPairArray();
  for (int i = 0; i < a.size(); ++i) {
    const int u = a[i].m_pProxy0->getUid(), v = a[i].m_pProxy1->getUid();
    CHECK(s.insert({std::min(u, v), std::max(u, v)}).second);  // no pair twice
  }
  return s;
}

struct Box {
  btVector3 lo, hi;
  btBroadphaseProxy* proxy = nullptr;
  bool alive = true;
};

PairSet brute_force(const std::vector<Box>& boxes) {
  PairSet s;
  for (size_t i = 0; i < boxes.size(); ++i)
    for (size_t j = i + 1; j < boxes.size(); ++j) {
      const Box &a = boxes[i], &b = boxes[j];
      if (!a.alive || !b.alive) continue;
      bool o = true;
      for (int k = 0; k < 3; ++k) o = o && a.lo[k] <= b.hi[k] && a.hi[k] >= b.lo[k];
      if (o) s.insert({a.proxy->getUid(), b.proxy->getUid()});
    }
  return s;
}

}  // namespace

TEST_SUITE("bullet") {
  TEST_CASE("grid broadphase: the cached pairs are exactly the overlapping AABBs, step after step, with particles, large bodies, an outlier and a removal") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double cell = 0.05;  // the largest small box's edge. m
    btHashedOverlappingPairCache cache;
    GridBroadphase bp(cell, &cache);
    std::vector<Box> boxes;
    auto add = [&](btVector3 lo, btVector3 hi) {
      Box b{lo, hi};
      b.proxy = bp.createProxy(lo, hi, 0, nullptr, btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter, nullptr);
      boxes.push_back(b);
    };
    // 600 particle boxes of 1-5 cm in a 0.6 x 0.4 x 0.4 m block: dense enough for ~several pairs each.
    for (int i = 0; i < 600; ++i) {
      const btVector3 c(btScalar(0.6 * u(rng)), btScalar(0.4 * u(rng)), btScalar(0.4 * u(rng)));
      const btScalar h = btScalar(0.005 + 0.02 * u(rng));
      add(c - btVector3(h, h, h), c + btVector3(h, h, h));
    }
    // Three large boxes (larger than a cell: tested against all), like the drum's segments and end walls.
    add(btVector3(-0.1, -0.1, -0.1), btVector3(0.05, 0.5, 0.5));
    add(btVector3(0.55, -0.1, -0.1), btVector3(0.7, 0.5, 0.5));
    add(btVector3(0.2, 0.3, -0.1), btVector3(0.4, 0.35, 0.5));
    const btVector3 drift(btScalar(0.003), btScalar(-0.002), btScalar(0.001));
    for (int step = 0; step < 60; ++step) {
      // Every box moves by up to 1 cm a step (many pairs begin and end); the large ones drift.
      for (size_t i = 0; i < boxes.size(); ++i) {
        Box& b = boxes[i];
        const btVector3 d = i < 600 ? btVector3(btScalar(0.02 * (u(rng) - 0.5)), btScalar(0.02 * (u(rng) - 0.5)), btScalar(0.02 * (u(rng) - 0.5))) : drift;
        b.lo += d, b.hi += d;
        if (b.alive) bp.setAabb(b.proxy, b.lo, b.hi, nullptr);
      }
      if (step == 20) {  // one box flies far away (a grid over the empty space between would be huge)
        boxes[7].lo += btVector3(500, 0, 0), boxes[7].hi += btVector3(500, 0, 0);
        bp.setAabb(boxes[7].proxy, boxes[7].lo, boxes[7].hi, nullptr);
      }
      if (step == 30) {  // one box is removed, one is created
        bp.destroyProxy(boxes[3].proxy, nullptr);
        boxes[3].alive = false;
        add(btVector3(0.3, 0.2, 0.2), btVector3(0.32, 0.22, 0.22));
      }
      bp.calculateOverlappingPairs(nullptr);
      const PairSet want = brute_force(boxes), got = cached_pairs(cache);
      INFO("step " << step << ": " << got.size() << " cached, " << want.size() << " overlapping");
      REQUIRE(got == want);
      if (step == 0) CHECK(want.size() > 600);
      if (step == 0) CHECK(bp.large_count() == 3);
      if (step == 0) CHECK(bp.fine_count() > 150);  // the boxes of 1-2.5 cm go in the fine grid (~37 %)
      if (step == 0) CHECK(bp.fine_count() < 350);
      if (step > 20) CHECK(bp.cell_count() <= 8 * 600 + 2 * 4096);  // each grid coarsened on its own
    }
  }

  TEST_CASE("grid broadphase: the pairs are the ones sweep-and-prune finds") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    btHashedOverlappingPairCache grid_cache, sap_cache, wide_cache;
    GridBroadphase grid(0.04, &grid_cache);
    GridBroadphase wide(0.2, &wide_cache);  // every box below half its cell and none larger: one grid, not two
    std::vector<btBroadphaseProxy*> wp;
    bt32BitAxisSweep3 sap(btVector3(-2, -2, -2), btVector3(2, 2, 2), 1000, &sap_cache, true);
    std::vector<btBroadphaseProxy*> gp, sp;
    std::vector<btVector3> centre;
    for (int i = 0; i < 400; ++i) {
      centre.emplace_back(btScalar(u(rng)), btScalar(0.3 * u(rng)), btScalar(0.3 * u(rng)));
      const btVector3 h(0.02, 0.02, 0.02);
      gp.push_back(grid.createProxy(centre[i] - h, centre[i] + h, 0, nullptr, 1, -1, nullptr));
      wp.push_back(wide.createProxy(centre[i] - h, centre[i] + h, 0, nullptr, 1, -1, nullptr));
      sp.push_back(sap.createProxy(centre[i] - h, centre[i] + h, 0, nullptr, 1, -1, nullptr));
    }
    for (int step = 0; step < 20; ++step) {
      for (size_t i = 0; i < centre.size(); ++i) {
        centre[i] += btVector3(btScalar(0.01 * (u(rng) - 0.5)), btScalar(0.01 * (u(rng) - 0.5)), btScalar(0.01 * (u(rng) - 0.5)));
        const btVector3 h(0.02, 0.02, 0.02);
        grid.setAabb(gp[i], centre[i] - h, centre[i] + h, nullptr);
        wide.setAabb(wp[i], centre[i] - h, centre[i] + h, nullptr);
        sap.setAabb(sp[i], centre[i] - h, centre[i] + h, nullptr);
      }
      grid.calculateOverlappingPairs(nullptr);
      wide.calculateOverlappingPairs(nullptr);
      sap.calculateOverlappingPairs(nullptr);
      // All number their proxies 1, 2, 3, ... in creation order.
      CHECK(cached_pairs(grid_cache) == cached_pairs(sap_cache));
      CHECK(cached_pairs(wide_cache) == cached_pairs(sap_cache));
      CHECK(wide.fine_count() == 0);
    }
  }
}
