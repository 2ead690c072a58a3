// FrameTotals (engine/frame_totals.h): the DEM engine's block sums, made on its threads with each step, are
// the serial sum's bits; the observers that read them (charge_sums, the health monitor) get what they got
// from their own loops.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "charge/charge.h"
#include "engine/dem_engine.h"
#include "engine/frame_totals.h"
#include "observe/charge_state.h"
#include "scene/scene_loader.h"

using namespace millsim;

namespace {
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

TEST_CASE("frame totals: the DEM engine's, summed on two threads with its steps, are the serial block sums bit for bit" *
          doctest::test_suite("dem")) {
  const Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {"engine.kind=dem", "engine.dem.threads=2", "engine.dem.thread_policy=\"fixed\"",
                                                                        "charge.coal.fill_pct=3", "charge.coal.radius_m=0.006"});
  const Charge c = build_charge(s);
  REQUIRE(c.particles.size() > 2 * kFrameTotalsBlock);  // more than one block, with a part block at the end
  DemEngine e(s, c);
  for (int k = 0; k < 300; ++k) e.step();
  const Frame& f = e.frame();
  REQUIRE(f.totals_valid);
  Frame copy = f;
  copy.totals_valid = false;
  const FrameTotals serial = frame_totals(copy, s.run.gravity_m_s2), engine = f.totals;
  for (const auto& [name, a, b] : std::initializer_list<std::tuple<const char*, double, double>>{
           {"mass", engine.mass_kg, serial.mass_kg},
           {"kinetic", engine.kinetic_J, serial.kinetic_J},
           {"potential", engine.potential_J, serial.potential_J},
           {"angular momentum", engine.angular_momentum_x, serial.angular_momentum_x},
           {"gravity torque", engine.gravity_torque_x, serial.gravity_torque_x},
           {"mass moment y", engine.mass_moment.y(), serial.mass_moment.y()},
           {"translational kinetic", engine.translational_kinetic_J, serial.translational_kinetic_J},
           {"max speed", engine.max_speed2, serial.max_speed2},
           {"max radial", engine.max_radial2, serial.max_radial2},
           {"max |x|", engine.max_abs_x, serial.max_abs_x},
           {"ball speeds", engine.ball_speed_sum_m_s, serial.ball_speed_sum_m_s},
           {"highest airborne z", engine.highest_airborne_z_m, serial.highest_airborne_z_m}}) {
    INFO(name);
    CHECK(same_bits(a, b));
  }
  CHECK(engine.fastest == serial.fastest);
  CHECK(engine.airborne_balls == serial.airborne_balls);
  CHECK(engine.airborne_above_axis == serial.airborne_above_axis);
  CHECK(engine.finite);
  // Against a plain loop over the particles, to round-off (the blocks change only the order of the sums).
  double kinetic = 0, mass = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    kinetic += 0.5 * f.props->mass_kg[i] * f.velocity_m_s[i].squaredNorm() + 0.5 * f.props->inertia_kg_m2[i] * f.omega_rad_s[i].squaredNorm();
    mass += f.props->mass_kg[i];
  }
  CHECK(kinetic > 0);
  CHECK(engine.kinetic_J == doctest::Approx(kinetic).epsilon(1e-12));
  CHECK(charge_sums(f, s.run.gravity_m_s2).mass_kg == doctest::Approx(mass).epsilon(1e-12));
  // The balls' part (ChargeMotion, ChargeProfile), against a plain loop: a ball flies when it touches no ball
  // and no wall (coal does not hold it up), and cataracts when it flies above the axis.
  double speed = 0, highest = -1e300;
  int airborne = 0, above = 0;
  REQUIRE(f.props->balls > 0);
  REQUIRE(f.props->balls < int(f.size()));  // coal after the balls: not counted
  for (int i = 0; i < f.props->balls; ++i) {
    speed += f.velocity_m_s[size_t(i)].norm();
    if (f.ball_wall_contacts[size_t(i)] != 0) continue;
    ++airborne;
    if (f.position_m[size_t(i)].z() > 0) ++above, highest = std::max(highest, f.position_m[size_t(i)].z());
  }
  CHECK(speed > 0);
  CHECK(engine.ball_speed_sum_m_s == doctest::Approx(speed).epsilon(1e-12));
  CHECK(engine.airborne_balls == airborne);
  CHECK(engine.airborne_above_axis == above);
  CHECK(engine.highest_airborne_z_m == highest);
  // A frame without contact counts has no airborne balls to count (and reads none).
  Frame bare = copy;
  bare.contacts.clear();
  bare.ball_wall_contacts.clear();
  CHECK(frame_totals(bare, s.run.gravity_m_s2).airborne_balls == 0);
  CHECK(frame_totals(bare, s.run.gravity_m_s2).ball_speed_sum_m_s == serial.ball_speed_sum_m_s);
  // A non-finite particle: the totals say so (the health monitor then checks the particles one by one).
  copy.velocity_m_s[7].y() = std::nan("");
  CHECK_FALSE(frame_totals(copy, s.run.gravity_m_s2).finite);
  CHECK(frame_totals(copy, s.run.gravity_m_s2).fastest != 7);
}
