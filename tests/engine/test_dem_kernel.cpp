// The DEM engine's vector contact kernels (engine/dem/dem_pair_kernel.h) against the scalar law, bit for bit:
// contact by contact over random contacts that take every branch of contact_force, and a whole run of a
// scene with staves, lifters, end walls, coal, balls and rolling resistance.
// As the engine compiles the scalar law (engine/dem/dem_engine_impl.h): with Eigen's unaligned vectorisation a
// 3-vector's dot product sums (x0 + x1) + x2 instead of x0 + (x1 + x2), a different last bit.
#define EIGEN_UNALIGNED_VECTORIZE 0
#include <doctest/doctest.h>

#include <cstring>
#include <random>

#include "engine/dem/dem_contact_model.h"
#include "engine/dem/dem_engine.h"
#include "engine/dem/dem_pair_kernel.h"
#include "engine_helpers.h"
#include "run/runner.h"
#include "scene/scene_loader.h"

using namespace millsim;
using namespace millsim::dem_detail;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

/// A random contact and law: about half fresh, a third of the springs zero, some laws without tangential
/// stiffness or with rolling resistance, speeds from creeping to fast (so that Coulomb caps about half).
struct RandomContact {
  ContactLaw law;
  double kn = 0, kt = 0, cn = 0, i_eff = 0;
  bool fresh = false;
  ContactKinematics kin;
  Eigen::Vector3d spring;
};
RandomContact random_contact(std::mt19937_64& g, DemForceLaw force_law) {
  std::uniform_real_distribution<double> u(-1, 1), p(0, 1);
  auto vec = [&](double s) { return Eigen::Vector3d(s * u(g), s * u(g), s * u(g)); };
  RandomContact c;
  c.law.force_law = force_law;
  // Hertz-Mindlin: K_n = 4/3 E* sqrt(R*) for E* ~ 1e7-1e8 Pa, R* ~ 1 cm (N/m^1.5).
  c.kn = force_law == DemForceLaw::HertzMindlin ? 1e6 * (1 + 10 * p(g)) : 1e5 * (1 + 10 * p(g));
  c.kt = p(g) < 0.1 ? 0.0 : 2.0 / 7.0 * c.kn;
  c.law.ct_over_cn = std::sqrt(2.0 / 7.0 * c.kt / c.kn);
  c.law.friction = p(g) < 0.1 ? 0.0 : p(g);
  c.law.rolling_m = p(g) < 0.5 ? 0.0 : 1e-3 * p(g);
  c.cn = 50 * p(g);
  c.i_eff = 1e-5 * p(g);
  c.fresh = p(g) < 0.5;
  c.kin.n = vec(1).normalized();
  c.kin.overlap_m = 1e-4 * p(g);
  const double speed = std::pow(10.0, -3 + 4 * p(g));
  c.kin.v_half = vec(speed);
  c.kin.v_pred = c.kin.v_half + vec(0.01 * speed);
  c.kin.w_pred = p(g) < 0.1 ? Eigen::Vector3d::Zero() : vec(10);
  c.spring = p(g) < 0.3 ? Eigen::Vector3d::Zero() : vec(1e-5);
  return c;
}

}  // namespace

TEST_CASE("the vector wall kernel gives contact_force's forces and springs bit for bit, on every branch, both laws" * doctest::test_suite("dem")) {
  if (!pair_kernel_available()) {
    MESSAGE("no AVX2 on this CPU: the engine runs the scalar law only");
    return;
  }
  std::mt19937_64 g(11);
  constexpr int kN = 4000;
  const double dt = 3e-5;
  for (const DemForceLaw force_law : {DemForceLaw::Linear, DemForceLaw::HertzMindlin})
  for (const double spring_dt : {dt, 0.0}) {
    ContactBatch b(kWallFieldCount);
    b.reserve(kN);
    std::vector<RandomContact> in(kN);
    for (int q = 0; q < kN; ++q) {
      in[size_t(q)] = random_contact(g, force_law);
      const RandomContact& c = in[size_t(q)];
      const auto put = [&](int f, const Eigen::Vector3d& v) { b[f][q] = v.x(), b[f + 1][q] = v.y(), b[f + 2][q] = v.z(); };
      put(kWNx, c.kin.n), b[kWOverlap][q] = c.kin.overlap_m;
      put(kWVhX, c.kin.v_half), put(kWVpX, c.kin.v_pred), put(kWWpX, c.kin.w_pred), put(kWSx, c.spring);
      b[kWCn][q] = c.cn, b[kWFresh][q] = c.fresh ? 1.0 : 0.0;
      b[kWKn][q] = c.kn, b[kWKt][q] = c.kt, b[kWCtCn][q] = c.law.ct_over_cn, b[kWMu][q] = c.law.friction;
      b[kWRoll][q] = c.law.rolling_m, b[kWIeff][q] = c.i_eff;
    }
    wall_kernel(b, kN, dt, spring_dt, force_law == DemForceLaw::HertzMindlin);
    int capped = 0, rolling = 0, mismatches = 0;
    for (int q = 0; q < kN; ++q) {
      RandomContact& c = in[size_t(q)];
      ContactForce cf;
      contact_force<false>(c.law, c.kn, c.kt, c.cn, c.i_eff, dt, spring_dt, c.fresh, c.kin, c.spring, cf);
      const auto get = [&](int f) { return Eigen::Vector3d(b[f][q], b[f + 1][q], b[f + 2][q]); };
      const bool same = same_bits(get(kWFx), cf.force) && same_bits(get(kWTx), cf.tangential) && same_bits(get(kWRx), cf.rolling) &&
                        same_bits(b[kWFn][q], cf.normal) && same_bits(get(kWSx), c.spring);
      mismatches += !same;
      capped += cf.tangential.norm() >= c.law.friction * cf.normal * (1 - 1e-12) && cf.normal > 0;
      rolling += cf.rolling.squaredNorm() > 0;
    }
    INFO("law " << int(force_law) << ", spring_dt " << spring_dt << ": capped " << capped << ", rolling " << rolling);
    CHECK(mismatches == 0);
    // The random contacts reach the branches.
    CHECK(capped > kN / 10);
    CHECK(capped < kN * 9 / 10);
    CHECK(rolling > kN / 10);
  }
}

TEST_CASE("the vector kernels and the scalar law give the same run bit for bit: lifters, end walls, coal, rolling resistance, both laws" *
          doctest::test_suite("dem")) {
  for (const std::string law : {"linear", "hertz_mindlin"}) {
  INFO("contact law " << law);
  const std::vector<std::string> sets = {"engine.kind=dem", "engine.dem.contact_law=" + law,
                                         "run.settle_s=0.25",
                                         "run.duration_s=0.25",
                                         "run.startup_s=0.1",
                                         "run.spinup_s=0.1",
                                         "charge.coal.fill_pct=3",
                                         "charge.coal.radius_m=0.006",
                                         "contact.ball_ball.rolling_friction_m=0.0005",
                                         "contact.coal_coal.rolling_friction_m=0.0002",
                                         "outputs.tracker=false",
                                         "outputs.profile=false"};
  RunOptions o;
  Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", sets);
  const Charge one = test::charge_of({test::ball({0, 0, 0}, 0.01, 0.03, {0, 0, 0})});
  CHECK(DemEngine(s, one).info().settings.find(pair_kernel_available() ? "kernel=avx2" : "kernel=scalar") != std::string::npos);
  const RunOutcome vector_run = run_scene(s, o);
  s.engine.dem.kernel = DemKernel::Scalar;
  CHECK(DemEngine(s, one).info().settings.find("kernel=scalar") != std::string::npos);
  const RunOutcome scalar_run = run_scene(s, o);
  REQUIRE_FALSE(vector_run.failed);
  CHECK(vector_run.summary.count("coal") > 0);
  CHECK(vector_run.state_hash == scalar_run.state_hash);
  CHECK(vector_run.summary.number("power_W_per_m") == scalar_run.summary.number("power_W_per_m"));
  }
}
