// The shell impact map, the synthetic shell sensor and the angular peak finder on synthetic streams of
// known angle, and both observers on a short lab-mill run.
#include <doctest/doctest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include "cli_helpers.h"
#include "observer_helpers.h"
#include "engine/drum_geometry.h"
#include "observe/angular_histogram.h"
#include "observe/shell_impact_map.h"
#include "observe/shell_sensor.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "theory/theory.h"
#include "util/error.h"

using namespace millsim;
using millsim::test::temp_dir;
namespace fs = std::filesystem;

namespace {

constexpr double kR = 1.75;      // shell radius of the synthetic mill. m
constexpr double kOmega = 1.84;  // drum speed. rad/s

/// Unit vector from the axis to shell angle theta (deg): theta = atan2(-y, -z).
Eigen::Vector3d radial(double theta_deg) {
  const double t = theta_deg * M_PI / 180;
  return Eigen::Vector3d(0, -std::sin(t), -std::cos(t));
}

/// A shell contact of particle i at shell angle theta with normal impulse J.
WallContact shell_contact(int i, double theta_deg, double J) {
  WallContact c;
  c.particle = i;
  c.wall = WallKind::Shell;
  c.point_m = kR * radial(theta_deg);
  c.normal = -radial(theta_deg);
  c.normal_impulse_Ns = J;
  return c;
}

/// A stream of frames in which balls strike the shell: `peak_share` of the impacts at N(theta0, 6 deg) at
/// 3 m/s, the rest uniform round the shell at 1.5 m/s; besides, 40 balls rest on the shell (in contact every
/// step, never an impact) and 20 others touch it every 4th step at 1 cm/s (chatter below the threshold).
struct ImpactStream {
  int balls = 400;
  double theta0 = 317.3, peak_share = 0.5, dt = 2e-3;
  std::shared_ptr<ParticleProps> props;
  std::vector<double> angle;  // the angle each impactor will strike at next. deg
  std::mt19937 rng{12345};

  ImpactStream() {
    props = std::make_shared<ParticleProps>();
    for (int i = 0; i < balls; ++i) {
      props->radius_m.push_back(0.025);
      props->mass_kg.push_back(0.5);
      props->inertia_kg_m2.push_back(1.25e-4);
      props->species.push_back(Species::Ball);
    }
    props->balls = balls;
    angle.assign(size_t(balls), 0.0);
    for (auto& a : angle) a = draw();
  }
  double draw() {
    std::uniform_real_distribution<double> u(0, 1);
    std::normal_distribution<double> n(theta0, 6.0);
    return u(rng) < peak_share ? n(rng) : 360 * u(rng);
  }
  bool strong(double a) const { return std::abs(wrap_deg(a - theta0 + 180) - 180) < 30; }
  /// Frame k: impactors are balls 60.. with (i + k) % 34 == 0; their velocity in frame k - 1 approaches
  /// the point they strike in frame k.
  Frame frame(int k) {
    Frame f;
    f.props = props;
    f.step = k;
    f.dt_s = dt;
    f.time_s = k * dt;
    f.drum_speed_rad_s = kOmega;
    f.drum_angle_rad = kOmega * f.time_s;
    f.position_m.assign(size_t(balls), Eigen::Vector3d::Zero());
    f.velocity_m_s.assign(size_t(balls), Eigen::Vector3d::Zero());
    f.omega_rad_s.assign(size_t(balls), Eigen::Vector3d::Zero());
    f.contacts.assign(size_t(balls), 0);
    f.ball_wall_contacts.assign(size_t(balls), 0);
    for (int i = 0; i < 40; ++i) f.wall_contacts.push_back(shell_contact(i, 9.0 * i, 5e-3));
    for (int i = 40; i < 60; ++i)
      if ((i + k) % 4 == 0) f.wall_contacts.push_back(shell_contact(i, 18.0 * i, 1e-4));
    for (int i = 40; i < 60; ++i) f.velocity_m_s[size_t(i)] = 0.01 * radial(18.0 * i);
    for (int i = 60; i < balls; ++i) {
      if ((i + k) % 34 == 0) {
        f.wall_contacts.push_back(shell_contact(i, angle[size_t(i)], 1.0));
        angle[size_t(i)] = draw();
      }
      // Approach velocity for the next strike (relative to the moving shell surface there).
      const double a = angle[size_t(i)];
      const Eigen::Vector3d p = kR * radial(a), v_wall(0, kOmega * p.z(), -kOmega * p.y());
      f.velocity_m_s[size_t(i)] = v_wall + (strong(a) && (i % 2 == 0) ? 3.0 : 1.5) * radial(a);
    }
    return f;
  }
};

Scene synthetic_scene() {
  Scene s = default_scene();
  s.name = "synthetic";
  s.mill.radius_m = kR;
  s.mill.speed_rad_s = kOmega;
  s.run.startup_s = 0.0;
  return s;
}

/// Runs frames 0..steps of the stream, each passed through `shape`, through the observer in the synthetic
/// mill, and returns the summary fields it writes.
Measurements feed(
    Observer& o, ImpactStream& st, int steps, const std::function<Frame(Frame)>& shape = [](Frame f) { return f; }) {
  return millsim::test::observe_frames(o, synthetic_scene(), steps, [&](int k) { return shape(st.frame(k)); });
}

}  // namespace

TEST_SUITE("impacts") {
  TEST_CASE("the peak of a smoothed circular density: angle, width, and the wrap at 0/360 deg") {
    for (double theta0 : {317.3, 0.4, 359.2, 91.77}) {
      AngularHistogram h(1.0);
      // A Gaussian of sigma 5 deg (FWHM 11.77 deg) over a flat background of 1/10 of its peak.
      for (int i = 0; i < 360; ++i) {
        const double c = h.center_deg(i), d = wrap_deg(c - theta0 + 180) - 180;
        h.add(c, std::exp(-0.5 * d * d / 25.0) + 0.1);
      }
      const AngularPeak p = find_angular_peak(h.smoothed_density(0), 1.0);
      REQUIRE(p.found);
      CHECK(std::abs(wrap_deg(p.theta_deg - theta0 + 180) - 180) < 0.1);
      // Half maximum of (g + 0.1) at 0.55: width 2 sigma sqrt(2 ln(1/0.45)).
      CHECK(p.width_deg == doctest::Approx(2 * 5 * std::sqrt(2 * std::log(1 / 0.45))).epsilon(0.02));
      // Smoothing widens the peak but does not move it.
      const AngularPeak q = find_angular_peak(h.smoothed_density(3.0), 1.0);
      CHECK(std::abs(wrap_deg(q.theta_deg - theta0 + 180) - 180) < 0.1);
      CHECK(q.width_deg > p.width_deg);
    }
    AngularHistogram flat(2.0);
    for (int i = 0; i < 180; ++i) flat.add(flat.center_deg(i), 1.0);
    CHECK_FALSE(find_angular_peak(flat.smoothed_density(3.0), 2.0).found);  // no peak in a uniform map
    CHECK_FALSE(find_angular_peak(AngularHistogram(1.0).smoothed_density(3.0), 1.0).found);
    CHECK_THROWS(AngularHistogram(7.0));
  }

  TEST_CASE("a map's width carries a jackknife standard error that matches the spread of independent windows") {
    // Blocks of impacts at Gaussian angles (sigma 8 deg: FWHM 18.8 deg before smoothing) over a flat floor: the
    // width of each of 120 independent windows scatters with a standard deviation; the jackknife error of one
    // window must estimate it (within 30 %, the jackknife's own scatter being averaged over the 120).
    std::mt19937_64 rng(7);
    std::normal_distribution<double> g(0.0, 8.0);
    std::uniform_real_distribution<double> u(0.0, 360.0);
    const int windows = 120, blocks = 20, per_block = 60;
    std::vector<double> widths, ses;
    for (int w = 0; w < windows; ++w) {
      std::vector<AngularHistogram> bl(blocks, AngularHistogram(1.0));
      AngularHistogram whole(1.0);
      for (auto& b : bl) {
        for (int k = 0; k < per_block; ++k) b.add(330.0 + g(rng), 1.0);
        for (int k = 0; k < per_block / 6; ++k) b.add(u(rng), 1.0);
        whole.add(b);
      }
      const ShellPeak p = shell_peak(whole, bl, 3.0);
      REQUIRE(p.peak.found);
      REQUIRE(std::isfinite(p.width_se_deg));
      widths.push_back(p.peak.width_deg);
      ses.push_back(p.width_se_deg);
    }
    double mw = 0, ms = 0;
    for (int w = 0; w < windows; ++w) mw += widths[size_t(w)] / windows, ms += ses[size_t(w)] / windows;
    double var = 0;
    for (double x : widths) var += (x - mw) * (x - mw) / (windows - 1);
    const double sd = std::sqrt(var);
    INFO("mean width " << mw << " deg, its scatter " << sd << " deg, mean jackknife error " << ms << " deg");
    CHECK(mw == doctest::Approx(2 * std::sqrt(2 * std::log(2.0)) * std::sqrt(64.0 + 9.0)).epsilon(0.1));
    CHECK(ms > 0.7 * sd);
    CHECK(ms < 1.3 * sd);
    // Fewer than 3 blocks: no error.
    CHECK(std::isnan(shell_peak(AngularHistogram(1.0), std::vector<AngularHistogram>(2, AngularHistogram(1.0)), 3.0).width_se_deg));
  }

  TEST_CASE("shell impact map: a synthetic impact stream of known angle gives that angle within 0.5 deg") {
    ImpactStream st;
    ShellImpactMap map;
    const int steps = 3000;  // 6 s, ~1.8 revolutions, ~30 000 impacts
    const Measurements j = feed(map, st, steps);
    // Impacts: one per impactor strike; the resting balls and the chatter are not impacts.
    long strikes = 0;
    for (int k = 1; k <= steps; ++k)
      for (int i = 60; i < st.balls; ++i) strikes += (i + k) % 34 == 0;
    CHECK(j.count("shell_impacts") == strikes);
    const double peak = j.number("theta_peak_shell_deg");
    INFO("peak ", peak, " width ", j.number("theta_peak_width_deg"), " se ", j.number("theta_peak_shell_se_deg"));
    CHECK(std::abs(peak - st.theta0) < 0.5);
    // The spread is sampled (12 blocks of 0.5 s over the 6 s) and small against the width of the peak.
    CHECK(j.count("theta_peak_blocks") == 12);
    CHECK(j.number("theta_peak_shell_se_deg") < 1.0);
    CHECK(j.number("theta_peak_width_deg") > 10.0);
    CHECK(j.number("theta_peak_width_deg") < 25.0);
    // The resting contacts carry the load: 40 balls at 5e-3 N s per step dominate the normal impulse.
    CHECK(map.impact_energy().total() == doctest::Approx(j.number("shell_impact_energy_J")));
    // No flights in this stream: the paper-construction map is empty and says so.
    CHECK(j.count("charge_impacts") == 0);
    CHECK(std::isnan(j.number("theta_peak_charge_deg")));
  }

  TEST_CASE("shell sensor: impulses at a fixed angle while the shell turns give that angle within 0.5 deg") {
    ImpactStream st;
    ShellSensor sensor;
    const Measurements j = feed(sensor, st, 3000);
    REQUIRE(std::isfinite(j.number("theta_peak_sensor_deg")));
    const double peak = j.number("theta_peak_sensor_deg");
    INFO("sensor peak ", peak, " width ", j.number("theta_peak_sensor_width_deg"));
    CHECK(std::abs(peak - st.theta0) < 0.5);
  }

  TEST_CASE("shell sensor: a steady load does not vibrate, a steady load with impacts peaks at the impacts") {
    // A constant, smooth load band (the charge's weight in the fixed frame) and nothing else: the high-pass
    // leaves only the passes' edges, far below an impact stream's energy.
    // Two streams of the same seed: the same frames, with and without their impacts.
    ImpactStream st_quiet, st_loud;
    ShellSensor quiet, loud;
    auto load = [](bool impacts) {
      return [impacts](Frame f) {
        if (!impacts) f.wall_contacts.clear();
        for (int a = 200; a <= 340; a += 2) f.wall_contacts.push_back(shell_contact(0, a, 2e-2 * f.dt_s / 2e-3));
        return f;
      };
    };
    feed(quiet, st_quiet, 3000, load(false));
    const Measurements jl = feed(loud, st_loud, 3000, load(true));
    CHECK(quiet.vibration().total() < 0.05 * loud.vibration().total());
    REQUIRE(std::isfinite(jl.number("theta_peak_sensor_deg")));
    CHECK(std::abs(jl.number("theta_peak_sensor_deg") - st_loud.theta0) < 1.0);
  }

  TEST_CASE("a lab-mill run with both observers writes the maps and the peak angles") {
    const std::string dir = temp_dir("impacts");
    const Scene s = load_scene(std::string(MILLSIM_SCENES_DIR) + "/lab/lab_mill.toml",
                               {"run.duration_s=1.5", "outputs.shell_impacts=true", "outputs.shell_sensor=true", "outputs.tracker=true"});
    RunOptions ro;
    ro.out_dir = dir;
    const RunOutcome out = run_scene(s, ro);
    REQUIRE_FALSE(out.failed);
    const auto& j = out.summary;
    CHECK(j.count("shell_impacts") > 100);
    for (const char* k : {"theta_peak_shell_deg", "theta_peak_sensor_deg", "theta_peak_load_deg"}) {
      INFO(k);
      REQUIRE(std::isfinite(j.number(k)));
      CHECK(j.number(k) >= 0.0);
      CHECK(j.number(k) < 360.0);
    }
    // The charge rests on the rising side and the toe; the load peak lies in the lower half of the shell.
    const double load = j.number("theta_peak_load_deg");
    CHECK((load < 90.0 || load > 270.0));
    for (const char* f : {"shell_impacts.csv", "shell_sensor.csv", "shell_sensor_map.csv"}) CHECK(fs::exists(fs::path(dir) / f));
    // A header, then one row per degree; no comment lines (the smoothing and window are in summary.json).
    std::ifstream csv(fs::path(dir) / "shell_impacts.csv");
    std::string line;
    int rows = 0;
    while (std::getline(csv, line)) rows += line.rfind('#', 0) == 0 ? 1000 : 1;
    CHECK(rows == 1 + 360);
    CHECK(j.number("shell_impact_window_s") > 0);
    CHECK(j.number("shell_sensor_smoothing_sigma_deg") > 0);
    CHECK(millsim::test::slurp((fs::path(dir) / "shell_sensor.csv").string()).rfind("t_s,theta_sensor_deg,force_N,vibration_N\n", 0) == 0);
    fs::remove_all(dir);
  }
}

TEST_SUITE("impacts") {
  TEST_CASE("the shell sensor refuses an engine step too coarse for its response, before any file is written") {
    const std::string dir = temp_dir("sensor_dt");
    const Scene s = load_scene(std::string(MILLSIM_SCENES_DIR) + "/lab/lab_mill.toml", {"outputs.shell_sensor=true", "engine.dt_s=0.004"});
    RunOptions ro;
    ro.out_dir = dir;
    CHECK_THROWS_WITH_AS(run_scene(s, ro), doctest::Contains("outputs.shell_sensor"), InputError);
    CHECK_FALSE(fs::exists(dir));
  }
}
