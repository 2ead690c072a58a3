// Coal in Bullet: small isolated cases of a light coal sphere under heavy steel (docs/bullet.md, "Coal in
// Bullet"). (a) a coal sphere pinched between a falling ball and the liner; (b) a coal layer under a ball
// bed, the drum at rest and turning; (c) a lifter face carrying coal with balls on it. Each at ball/coal
// mass ratios 10, 20 (20 mm coal) and 160 (10 mm coal), in the paper mill (R = 1.75 m, 17.57 r/min) at
// the engine's automatic step, as the paper scenes run.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "charge/charge.h"
#include "engine/bullet/bullet_engine.h"
#include "engine/drum_geometry.h"
#include "engine/engine.h"
#include "engine_helpers.h"
#include "scene/scene_loader.h"

using namespace millsim;
using namespace millsim::test;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSteel = 7800, kCoal = 1300;  // kg/m^3

/// A ball/coal pair of the paper's charge: coal of radius rc and a ball `ratio` times its mass.
struct Pair {
  double rc, ratio;
  double mc() const { return 4.0 / 3 * kPi * rc * rc * rc * kCoal; }
  double mb() const { return ratio * mc(); }
  double rb() const { return rc * std::cbrt(ratio * kCoal / kSteel); }
  std::string name() const {
    std::ostringstream o;
    o << "coal r " << rc * 1000 << " mm, ball r " << rb() * 1000 << " mm (mass ratio " << ratio << ")";
    return o.str();
  }
};
const Pair kPairs[] = {{0.02, 10}, {0.02, 20}, {0.01, 160}};

Particle coal(const Eigen::Vector3d& x, const Pair& p) {
  Particle q = ball(x, p.rc, p.mc());
  q.species = Species::Coal;
  return q;
}
Particle steel(const Eigen::Vector3d& x, const Pair& p, const Eigen::Vector3d& v = Eigen::Vector3d::Zero()) { return ball(x, p.rb(), p.mb(), v); }

/// The paper mill (scenes/paper/fill10.toml) as a thin slice, with the given overrides; the charge is built by hand.
Scene paper(const std::vector<std::string>& extra) {
  std::vector<std::string> sets = {"engine.kind=bullet", "outputs.tracker=false", "outputs.profile=false", "run.startup_s=0.5", "run.spinup_s=0.5"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_scene(MILLSIM_SCENES_DIR "/paper/fill10.toml", sets);
}

/// Extra scene keys for every case, from MILLSIM_COAL_SETS ("key=value;key=value"): for trying settings
/// (the table in docs/bullet.md, "Coal in Bullet", was made so).
std::vector<std::string> env_sets() {
  std::vector<std::string> out;
  if (const char* e = std::getenv("MILLSIM_COAL_SETS")) {
    std::string s = e;
    size_t a = 0;
    while (a < s.size()) {
      size_t b = s.find(';', a);
      if (b == std::string::npos) b = s.size();
      if (b > a) out.push_back(s.substr(a, b - a));
      a = b + 1;
    }
  }
  return out;
}
std::vector<std::string> with_env(std::vector<std::string> v) {
  const auto e = env_sets();
  v.insert(v.end(), e.begin(), e.end());
  return v;
}

/// The deepest overlap of a contact that involves coal, over the steps watched: overlap / coal radius.
struct Worst {
  double rel = 0;
  double time_s = 0;
  std::string kind;  // "coal-wall", "coal-ball", "coal-coal"
  void watch(const Frame& f) {
    const auto& P = *f.props;
    for (const auto& w : f.wall_contacts)
      if (P.species[size_t(w.particle)] == Species::Coal && w.overlap_m / P.radius_m[size_t(w.particle)] > rel)
        rel = w.overlap_m / P.radius_m[size_t(w.particle)], time_s = f.time_s, kind = "coal-wall";
    for (size_t i = size_t(P.balls); i < f.size(); ++i)
      for (size_t j = 0; j < f.size(); ++j) {
        if (j == i || (j >= size_t(P.balls) && j < i)) continue;
        const double ov = P.radius_m[i] + P.radius_m[j] - (f.position_m[i] - f.position_m[j]).norm();
        const double r = std::min(P.radius_m[i], P.radius_m[j]);
        if (ov / r > rel) rel = ov / r, time_s = f.time_s, kind = j < size_t(P.balls) ? "coal-ball" : "coal-coal";
      }
  }
};

/// No two particles overlap and none crosses the circle of radius R - 1 mm at the start.
void require_clear(const Charge& c, double R) {
  int bad = 0;
  for (size_t i = 0; i < c.particles.size(); ++i) {
    const auto& p = c.particles[i];
    if (std::hypot(p.position_m.y(), p.position_m.z()) + p.radius_m >= R - 0.0005) ++bad;
    for (size_t j = i + 1; j < c.particles.size(); ++j)
      if ((p.position_m - c.particles[j].position_m).norm() <= p.radius_m + c.particles[j].radius_m) ++bad;
  }
  REQUIRE(bad == 0);
}

/// Centre of a sphere of radius r whose surface is `depth` inside the circle of radius R at shell angle a, at axial x.
Eigen::Vector3d at_shell(double x, double a, double R, double depth, double r) {
  const Eigen::Vector3d d = (R - depth - r) * radial_dir(a);
  return {x, d.y(), d.z()};
}

/// (a) A coal sphere resting on the bottom stave; a ball falls onto it at the step rule's impact speed
/// sqrt((omega R)^2 + 2 g R), head on or `offset` coal radii to the side, its first contact at `phase` of
/// a step. The worst coal overlap over 0.3 s.
Worst pinch(const Pair& p, double phase, double offset, const std::vector<std::string>& sets = {}) {
  const Scene s = paper(with_env([&] {
    std::vector<std::string> v = {"mill.liner.lifters=0", "run.slice_length_m=0.2", "run.settle_s=1", "run.duration_s=1"};
    v.insert(v.end(), sets.begin(), sets.end());
    return v;
  }()));
  const double R = s.mill.radius_m, w = s.mill.speed_rad_s;
  const double v = std::sqrt(w * w * R * R + 2 * s.run.gravity_m_s2 * R);
  Charge c0 = charge_of({coal({0, 0, -R + p.rc}, p)});
  const double dt = BulletEngine::checked_dt(s, c0);
  // Centres approach at v: contact when the centre distance is rb + rc, after (2 + phase) steps.
  const double dy = offset * p.rc;
  const double dz_touch = std::sqrt(std::pow(p.rb() + p.rc, 2) - dy * dy);
  const double z0 = -R + p.rc + dz_touch + (2 + phase) * v * dt;
  Charge c = charge_of({steel({0, dy, z0}, p, {0, 0, -v}), coal({0, 0, -R + p.rc}, p)});  // balls first
  require_clear(c, R + 0.001);
  auto e = make_engine(s, c);
  Worst worst;
  while (e->frame().time_s < -1 + 0.3) {
    e->step();
    worst.watch(e->frame());
  }
  return worst;
}

/// Appends a layer of spheres (make(x) at each site) on the arc |a R| <= half_width at `depth` inside the
/// circle of radius R, in rows along x across the slice; `shift` offsets the sites by half a spacing.
template <class Make>
void arc_layer(std::vector<Particle>& out, const Scene& s, double r, double depth, double half_width, bool shift, Make make) {
  const double R = s.mill.radius_m, L = s.run.slice_length_m, sp = 2 * r + 0.002;
  const int nx = int(std::floor((L - 0.002) / sp));
  const double rho = R - depth - r;
  const double off = shift ? 0.5 : 0.0;
  for (int k = -int(half_width / sp); k <= int(half_width / sp); ++k) {
    const double a = (k + off) * sp / rho;
    for (int i = 0; i < nx - (shift ? 1 : 0); ++i) out.push_back(make(at_shell((i + off - 0.5 * (nx - 1)) * sp, a, R, depth, r)));
  }
}

/// (b) A layer of coal on the bottom of the shell (no lifters) under `layers` layers of balls, 0.5 m wide,
/// dropped from 1-2 mm and left to settle 1 s with the drum at rest, then turned at the mill's speed for
/// 1 s. The worst coal overlap at rest after 0.4 s (the bed settled), and while turning.
struct BedResult {
  Worst drop, rest, turning;
};
BedResult bed(const Pair& p, int layers, const std::vector<std::string>& sets = {}) {
  const Scene s = paper(with_env([&] {
    std::vector<std::string> v = {"mill.liner.lifters=0", "run.slice_length_m=0.2", "run.settle_s=1", "run.duration_s=1"};
    v.insert(v.end(), sets.begin(), sets.end());
    return v;
  }()));
  std::vector<Particle> balls, coals;
  arc_layer(coals, s, p.rc, 0.001, 0.25, false, [&](const Eigen::Vector3d& x) { return coal(x, p); });
  for (int j = 0; j < layers; ++j)
    arc_layer(balls, s, p.rb(), 2 * p.rc + 0.003 + j * (2 * p.rb() + 0.002), 0.25, j % 2 == 1, [&](const Eigen::Vector3d& x) { return steel(x, p); });
  balls.insert(balls.end(), coals.begin(), coals.end());  // balls first
  Charge c = charge_of(balls);
  require_clear(c, s.mill.radius_m);
  auto e = make_engine(s, c);
  BedResult out;
  while (e->frame().time_s < 1.0 - 1e-9) {
    e->step();
    const double t = e->frame().time_s;
    (t < -0.6 ? out.drop : t < 0 ? out.rest : out.turning).watch(e->frame());
  }
  return out;
}

/// (c) Lifter bars of 5 x 5 cm (36, as the paper scene with e = 0.5); ahead of the bar at 5 deg a block of
/// coal 4 long and 3 high against its face and the shell, two layers of balls on it. 0.3 s at rest, then
/// the drum turns at the mill's speed: the worst coal overlap while the bar carries them to 150 deg, and
/// over the 0.5 s after (they slide off and land).
struct LiftResult {
  Worst settle, carry, after;
};
LiftResult lifter(const Pair& p, const std::vector<std::string>& sets = {}) {
  const Scene s = paper(with_env([&] {
    std::vector<std::string> v = {"mill.liner.lifters=36", "mill.liner.lifter_height_m=0.05", "mill.liner.lifter_width_m=0.05",
                                  "run.slice_length_m=0.2", "run.settle_s=0.3", "run.duration_s=2"};
    v.insert(v.end(), sets.begin(), sets.end());
    return v;
  }()));
  const DrumGeometry g = make_drum_geometry(s);
  const DrumBox& bar = g.lifters[0];
  const double R = s.mill.radius_m, L = s.run.slice_length_m, aL = bar.angle_rad, hw = bar.half_tangential_m;
  auto site = [&](double x, double t, double depth, double r) {
    const double rho = R - depth - r;
    const Eigen::Vector3d q = std::sqrt(rho * rho - t * t) * radial_dir(aL) + t * tangential_dir(aL);
    return Eigen::Vector3d(x, q.y(), q.z());
  };
  std::vector<Particle> balls, coals;
  const double sc = 2 * p.rc + 0.001, sb = 2 * p.rb() + 0.001;
  const int nxc = int(std::floor((L - 0.002) / (sc + 0.001))), nxb = int(std::floor((L - 0.002) / (sb + 0.001)));
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < nxc; ++k)
        coals.push_back(coal(site((k - 0.5 * (nxc - 1)) * (sc + 0.001), hw + p.rc + 0.001 + i * sc, 0.001 + j * sc, p.rc), p));
  const int nt = int(std::floor(4 * sc / sb));
  for (int l = 0; l < 2; ++l)
    for (int i = 0; i < nt; ++i)
      for (int k = 0; k < nxb; ++k)
        balls.push_back(steel(site((k - 0.5 * (nxb - 1)) * (sb + 0.001), hw + p.rb() + 0.001 + i * sb, 0.002 + 3 * sc + l * sb, p.rb()), p));
  balls.insert(balls.end(), coals.begin(), coals.end());
  Charge c = charge_of(balls);
  require_clear(c, R);
  auto e = make_engine(s, c);
  const double t150 = (150 * kPi / 180 - aL) / s.mill.speed_rad_s;
  LiftResult out;
  while (e->frame().time_s < t150 + 0.5) {
    e->step();
    const double t = e->frame().time_s;
    (t < 0 ? out.settle : t < t150 ? out.carry : out.after).watch(e->frame());
  }
  return out;
}

/// (a') The kick: a ball at the impact speed strikes a coal sphere whose neighbour lies 0.5 mm beyond it on
/// the same line (no gravity, mid-drum, at the paper scene's automatic step). The struck coal leaves at up
/// to (1 + e) v and meets its neighbour before the next contact detection: the overlap is ~ that speed x dt.
/// Returns the worst coal overlap over 50 steps.
Worst kick(const Pair& p, double phase) {
  const Scene g = paper(with_env({"mill.liner.lifters=0", "run.slice_length_m=0.2", "run.settle_s=1", "run.duration_s=1"}));
  const double R = g.mill.radius_m, w = g.mill.speed_rad_s;
  const double v = std::sqrt(w * w * R * R + 2 * g.run.gravity_m_s2 * R);
  const double dt = BulletEngine::checked_dt(g, charge_of({coal({0, 0, 0}, p)}));
  Scene s = g;
  s.run.gravity_m_s2 = 0;
  s.engine.dt_s = dt;
  const double y0 = -(p.rb() + p.rc) - (1 + phase) * v * dt;
  Charge c = charge_of({steel({0, y0, 0}, p, {0, v, 0}), coal({0, 0, 0}, p), coal({0, 2 * p.rc + 0.0005, 0}, p)});
  auto e = make_engine(s, c);
  Worst worst;
  for (int i = 0; i < 50; ++i) {
    e->step();
    worst.watch(e->frame());
  }
  return worst;
}

}  // namespace

TEST_SUITE("bullet") {
  // Measured at the automatic step (coal_step_fraction 0.25), mass ratios 10 / 20 / 160: (a) 0.239, 0.239,
  // 0.700; (a') 0.314, 0.330, 0.320; (b) at rest 0.008-0.014 (20 mm) and 0.050-0.075 (10 mm), turning
  // 0.033-0.042 and 0.157-0.181; (c) carried 0.063, 0.116, 0.031, after 0.127, 0.058, 0.017. The bounds are
  // 1.2-2x those. At the old rule (coal_step_fraction = 0.5, set it through MILLSIM_COAL_SETS) (a) is 0.48,
  // 0.48, 1.70 and (a') 0.65-0.69: both fail. The 10 mm pinch (a, ratio 160) stays above the 0.4 aim: 20
  // sequential-impulse iterations cannot stop a 6.7 m/s ball on one light sphere (docs/bullet.md).
  TEST_CASE("coal (a): a coal sphere pinched between a falling ball and the liner") {
    const double bound[] = {0.30, 0.30, 0.85};
    for (int k = 0; k < 3; ++k) {
      const Pair& p = kPairs[k];
      double worst = 0;
      for (double offset : {0.0, 0.5})
        for (double phase : {0.05, 0.3, 0.55, 0.8}) {
          const Worst w = pinch(p, phase, offset);
          INFO(p.name() << ", offset " << offset << ", phase " << phase << ": worst " << w.rel << " (" << w.kind << ") at t = " << w.time_s);
          worst = std::max(worst, w.rel);
        }
      MESSAGE("(a) " << p.name() << ": worst coal overlap " << worst);
      CHECK(worst < bound[k]);
    }
  }

  TEST_CASE("coal (a'): a struck coal sphere kicked into its neighbour") {
    const double bound[] = {0.45, 0.45, 0.45};
    for (int k = 0; k < 3; ++k) {
      const Pair& p = kPairs[k];
      double worst = 0;
      for (double phase : {0.05, 0.3, 0.55, 0.8}) {
        const Worst w = kick(p, phase);
        INFO(p.name() << ", phase " << phase << ": worst " << w.rel << " (" << w.kind << ")");
        worst = std::max(worst, w.rel);
      }
      MESSAGE("(a') " << p.name() << ": worst coal overlap " << worst);
      CHECK(worst < bound[k]);
    }
  }

  TEST_CASE("coal (b): a coal layer under a ball bed, the drum at rest and turning") {
    for (const Pair& p : kPairs)
      for (int layers : {3, 6}) {
        const BedResult b = bed(p, layers);
        MESSAGE("(b) " << p.name() << ", " << layers << " ball layers: drop " << b.drop.rel << " (" << b.drop.kind << "), at rest " << b.rest.rel
                       << " (" << b.rest.kind << "), turning " << b.turning.rel << " (" << b.turning.kind << ")");
        CHECK(b.rest.rel < (p.ratio > 100 ? 0.12 : 0.03));
        CHECK(b.turning.rel < (p.ratio > 100 ? 0.25 : 0.08));
      }
  }

  TEST_CASE("coal (c): a lifter face carrying coal with balls on it") {
    for (const Pair& p : kPairs) {
      const LiftResult l = lifter(p);
      MESSAGE("(c) " << p.name() << ": settle " << l.settle.rel << " (" << l.settle.kind << "), carried " << l.carry.rel << " (" << l.carry.kind
                     << " at t " << l.carry.time_s << "), after " << l.after.rel << " (" << l.after.kind << " at t " << l.after.time_s << ")");
      CHECK(l.carry.rel < 0.2);
      CHECK(l.after.rel < 0.2);
    }
  }
}
