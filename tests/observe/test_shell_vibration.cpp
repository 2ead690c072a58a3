// The shell vibration observer on hand-made load histories, its refusal of a coarse step, and a lab-mill run.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <tuple>

#include "cli_helpers.h"
#include "engine/drum_geometry.h"
#include "observe/shell_vibration.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"

using namespace millsim;
namespace fs = std::filesystem;

namespace {

constexpr double kOmega = 1.84;  // drum speed of the hand-made histories. rad/s

/// A shell contact at fixed-frame shell angle theta (deg, from C in the rotation direction) pushing the shell
/// outward with impulse J (N s) over the step.
WallContact push(double theta_deg, double J, double R) {
  const double t = theta_deg * M_PI / 180;
  const Eigen::Vector3d radial(0, -std::sin(t), -std::cos(t));
  WallContact c;
  c.particle = 0;
  c.wall = WallKind::Shell;
  c.point_m = R * radial;
  c.normal = -radial;
  c.normal_impulse_Ns = J;
  return c;
}

/// The paper mill's shell with a low ceiling (fast), the whole run in the window from t = `window_from`.
Scene vibration_scene(double ceiling_hz, double window_from) {
  return load_scene(std::string(MILLSIM_SCENES_DIR) + "/paper/fill0.toml",
                    {"outputs.vibration.ceiling_hz=" + std::to_string(ceiling_hz), "outputs.vibration.band_low_hz=20",
                     "outputs.vibration.sample_rate_hz=" + std::to_string(4 * ceiling_hz),
                     "outputs.vibration.band_high_hz=" + std::to_string(0.8 * ceiling_hz), "run.spinup_s=0",
                     "run.startup_s=" + std::to_string(window_from), "run.duration_s=" + std::to_string(window_from + 2)});
}

/// Feeds `steps` frames of step dt, the drum turning at kOmega, each with the contacts `load(t, drum_deg)`.
Measurements feed(ShellVibration& v, const Scene& s, double dt, int steps,
                  const std::function<std::vector<WallContact>(double, double)>& load) {
  const DrumGeometry geometry = make_drum_geometry(s);
  EngineInfo info;
  info.dt_s = dt;
  const RunContext ctx{s, geometry, info, "", nullptr};
  auto props = std::make_shared<ParticleProps>();
  Frame f;
  f.props = props;
  f.dt_s = dt;
  v.begin(ctx, f);
  for (int k = 1; k <= steps; ++k) {
    f.time_s = k * dt;
    f.drum_angle_rad = kOmega * f.time_s;
    f.drum_speed_rad_s = kOmega;
    f.wall_contacts = load(f.time_s, f.drum_angle_rad * 180 / M_PI);
    v.observe(f);
  }
  Measurements m;
  v.finish(m, false);
  return m;
}

}  // namespace

TEST_SUITE("vibration") {
  TEST_CASE("a load turning with the shell leaves a sensor turning with it still; a load fixed in space does not") {
    const Scene s = vibration_scene(200, 2.0);
    const double R = s.mill.radius_m, dt = 2e-4;
    const int steps = static_cast<int>(4.0 / dt);
    ShellVibration turning(shell_vibration_settings(s)), fixed(shell_vibration_settings(s));
    // 2 kN on one point of the shell, brought on smoothly over the first second (no ringing): from t = 2 s the
    // shell is bent but still in its own frame.
    const auto ramp = [](double t) { return t < 1 ? 0.5 * (1 - std::cos(M_PI * t)) : 1.0; };
    const Measurements a = feed(turning, s, dt, steps, [&](double t, double drum) { return std::vector{push(40 + drum, 2e3 * ramp(t) * dt, R)}; });
    const Measurements b = feed(fixed, s, dt, steps, [&](double t, double) { return std::vector{push(330, 2e3 * ramp(t) * dt, R)}; });
    INFO("RMS turning ", a.number("vibration_rms_m_s2"), ", fixed ", b.number("vibration_rms_m_s2"));
    CHECK(b.number("vibration_rms_m_s2") > 0);
    CHECK(a.number("vibration_rms_m_s2") < 1e-3 * b.number("vibration_rms_m_s2"));
  }

  TEST_CASE("the response to a load history does not depend on the engine's step below the ceiling") {
    const Scene s = vibration_scene(250, 0.5);  // 1000 samples a second: 10 steps of 1e-4 s, 20 of 5e-5 s
    const double R = s.mill.radius_m;
    // A force at 320 deg that varies at 40 Hz and 170 Hz, and one at 20 deg at 90 Hz: impulses f(t) dt.
    const auto load = [&](double dt) {
      return [R, dt](double t, double) {
        const double f1 = 5e3 * (1 + 0.5 * std::sin(2 * M_PI * 40 * t) + 0.3 * std::sin(2 * M_PI * 170 * t));
        const double f2 = 3e3 * (1 + 0.8 * std::sin(2 * M_PI * 90 * t));
        return std::vector{push(320, f1 * dt, R), push(20, f2 * dt, R)};
      };
    };
    ShellVibration coarse(shell_vibration_settings(s)), fine(shell_vibration_settings(s));
    const Measurements a = feed(coarse, s, 1e-4, 25000, load(1e-4));
    const Measurements b = feed(fine, s, 5e-5, 50000, load(5e-5));
    REQUIRE(a.number("vibration_sample_rate_hz") == doctest::Approx(b.number("vibration_sample_rate_hz")));
    CHECK(a.number("vibration_rms_m_s2") == doctest::Approx(b.number("vibration_rms_m_s2")).epsilon(0.01));
    CHECK(a.number("vibration_band_rms_m_s2") == doctest::Approx(b.number("vibration_band_rms_m_s2")).epsilon(0.01));
    CHECK(std::abs(a.number("theta_peak_vibration_deg") - b.number("theta_peak_vibration_deg")) < 0.5);
  }

  TEST_CASE("impacts at one fixed-frame angle give the vibration peak there") {
    const Scene s = vibration_scene(500, 0.5);
    const double R = s.mill.radius_m, dt = 1e-4;
    std::mt19937 rng(7);
    std::normal_distribution<double> where(317.0, 3.0);
    std::uniform_real_distribution<double> u(0, 1);
    ShellVibration v(shell_vibration_settings(s));
    // About 200 impacts a second of 20 N s each (a ball of 3 kg at 7 m/s) near 317 deg, and a steady bed load.
    const Measurements m = feed(v, s, dt, 25000, [&](double, double) {
      std::vector<WallContact> c;
      for (int a = 300; a <= 400; a += 5) c.push_back(push(a, 1e4 * dt, R));
      if (u(rng) < 200 * dt) c.push_back(push(where(rng), 20.0, R));
      return c;
    });
    REQUIRE(std::isfinite(m.number("theta_peak_vibration_deg")));
    INFO("peak ", m.number("theta_peak_vibration_deg"), " width ", m.number("theta_peak_vibration_width_deg"), " se ",
         m.number("theta_peak_vibration_se_deg"));
    CHECK(std::abs(m.number("theta_peak_vibration_deg") - 317.0) < 5.0);
  }

  TEST_CASE("the shell's spread: a point load's map is narrow over a low floor, narrower still as damping rises") {
    // Random impacts at one fixed-frame angle, nothing else: the map is the shell's point spread. The paper's
    // shell has ~500 modes below 500 Hz, a mode every ~1 Hz against a half-power bandwidth of zeta f (5 Hz at
    // 250 Hz and 2 %): the modes overlap and add in phase only near the load. (Were they separate in frequency,
    // the mean square would be sum_n A_n cos^2(n (phi - phi0)), a floor at half the peak's.) More damping,
    // more overlap: a narrower peak over a lower floor. A wide map of a run is therefore the load's spread.
    auto spread = [](double zeta) {
      Scene s = vibration_scene(500, 0.5);
      s.mill.shell.damping_ratio = zeta;
      const double R = s.mill.radius_m, dt = 1e-4;
      std::mt19937 rng(11);
      std::uniform_real_distribution<double> u(0, 1);
      ShellVibration v(shell_vibration_settings(s));
      const Measurements m = feed(v, s, dt, 25000, [&](double, double) {
        std::vector<WallContact> c;
        if (u(rng) < 400 * dt) c.push_back(push(200.0, 20.0, R));
        return c;
      });
      const auto d = v.energy().smoothed_density(3.0);
      const double lo = *std::min_element(d.begin(), d.end()), hi = *std::max_element(d.begin(), d.end());
      return std::tuple{m.number("theta_peak_vibration_deg"), m.number("theta_peak_vibration_width_deg"), std::sqrt(lo / hi)};
    };
    const auto [peak_light, width_light, floor_light] = spread(0.02);
    const auto [peak_heavy, width_heavy, floor_heavy] = spread(0.3);
    INFO("light: peak ", peak_light, " width ", width_light, " floor ", floor_light, "; heavy: peak ", peak_heavy, " width ", width_heavy,
         " floor ", floor_heavy);
    CHECK(std::abs(peak_light - 200.0) < 5.0);
    CHECK(std::abs(peak_heavy - 200.0) < 5.0);
    CHECK(width_light < 25.0);   // measured 15.2 deg
    CHECK(floor_light < 0.3);    // measured 0.18 of the peak's RMS
    CHECK(floor_heavy < floor_light);
    CHECK(width_heavy < width_light);
  }

  TEST_CASE("the fourth-moment map finds rare strong impacts under a wide steady load the mean square spreads over") {
    // A bed's chatter: four weak impulses every step anywhere in 240-360 deg (fixed frame); the toe: 20 impulses
    // a second, 12 times as strong, at 330 deg. The chatter carries most of the mean square, so the RMS map is wide; the
    // fourth moment weights the strong transients and peaks narrowly at the toe.
    Scene s = vibration_scene(500, 0.5);
    const double R = s.mill.radius_m, dt = 1e-4;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    ShellVibration v(shell_vibration_settings(s));
    const Measurements m = feed(v, s, dt, 25000, [&](double, double) {
      std::vector<WallContact> c;
      for (int k = 0; k < 4; ++k) c.push_back(push(240.0 + 120.0 * u(rng), 10.0, R));
      if (u(rng) < 20 * dt) c.push_back(push(330.0, 120.0, R));
      return c;
    });
    const double w2 = m.number("theta_peak_vibration_width_deg"), w4 = m.number("theta_peak_vibration4_width_deg");
    const double p4 = m.number("theta_peak_vibration4_deg");
    INFO("mean square: width " << w2 << " deg; fourth moment: peak " << p4 << " deg, width " << w4 << " +- "
                               << m.number("theta_peak_vibration4_width_se_deg") << " deg");
    REQUIRE(std::isfinite(p4));
    CHECK(std::abs(p4 - 330.0) < 5.0);
    CHECK(w2 > 30.0);        // measured 40.8 deg
    CHECK(w4 < 0.5 * w2);    // measured 12.9 +- 4.6 deg
    CHECK(std::isfinite(m.number("theta_peak_vibration4_width_se_deg")));
    CHECK(std::isfinite(m.number("theta_peak_vibration4_se_deg")));
  }

  TEST_CASE("a step or sample rate too coarse for the ceiling is refused before the run, naming both") {
    ShellVibrationSettings s;
    s.shell.ceiling_hz = 1000;
    CHECK_NOTHROW(ShellVibration::check_step(s, 1e-4));
    try {
      ShellVibration::check_step(s, 1e-3);
      FAIL("no refusal");
    } catch (const InputError& e) {
      const std::string w = e.what();
      CHECK(w.find("outputs.vibration.ceiling_hz") != std::string::npos);
      CHECK(w.find("0.001") != std::string::npos);
    }
    s.sample_rate_hz = 1500;  // below twice the ceiling
    CHECK_THROWS_AS(ShellVibration::check_step(s, 1e-5), InputError);
    const Scene bad_band = [] {
      try {
        return load_scene(std::string(MILLSIM_SCENES_DIR) + "/paper/fill0.toml", {"outputs.vibration.band_high_hz=1500"});
      } catch (const InputError& e) {
        CHECK(std::string(e.what()).find("outputs.vibration.band_high_hz") != std::string::npos);
        return Scene{};
      }
    }();
    CHECK_FALSE(bad_band.outputs.vibration.enabled);
  }

  TEST_CASE("a lab-mill run with the shell model writes its files and a peak angle") {
    const std::string dir = millsim::test::temp_dir("vibration");
    const Scene s = load_scene(std::string(MILLSIM_SCENES_DIR) + "/lab/lab_mill.toml",
                               {"engine.kind=\"dem\"", "run.duration_s=1.0", "run.startup_s=0.5", "mill.shell.thickness_m=0.008", "mill.shell.liner_mass_kg_m2=60",
                                "outputs.vibration.ceiling_hz=2000", "outputs.vibration.band_high_hz=1500"});
    RunOptions ro;
    ro.out_dir = dir;
    const RunOutcome out = run_scene(s, ro);
    REQUIRE_FALSE(out.failed);
    const auto& j = out.summary;
    CHECK(j.count("vibration_modes") > 10);
    CHECK(j.number("vibration_rms_m_s2") > 0);
    REQUIRE(std::isfinite(j.number("theta_peak_vibration_deg")));
    CHECK(j.number("theta_peak_vibration_deg") >= 0.0);
    CHECK(j.number("theta_peak_vibration_deg") < 360.0);
    for (const char* f : {"shell_vibration.csv", "shell_vibration_psd.csv", "shell_vibration_map.csv"}) CHECK(fs::exists(fs::path(dir) / f));
  }
}

namespace {

/// An observer added after the shell's (RunOptions::extra_observers come last) that publishes the angles the
/// vibration figure marks, as the tracker and the impact map do.
struct LateAngles final : Observer {
  void observe(const Frame&) override {}
  FrameParts reads(const Frame&) const override { return FrameParts::totals; }
  void finish(Measurements& j, bool) override {
    j.put_number("theta_B_median_deg", 123.4);
    j.put_number("theta_peak_shell_deg", 234.5);
  }
};

}  // namespace

TEST_CASE("the vibration figure marks theta_B and the impact peak whatever the observers' order" * doctest::test_suite("vibration")) {
  const std::string dir = millsim::test::temp_dir("vibration_marks");
  const Scene s = load_scene(std::string(MILLSIM_SCENES_DIR) + "/lab/lab_mill.toml",
                             {"engine.kind=\"dem\"", "run.spinup_s=0", "run.duration_s=1.0", "run.startup_s=0.2",
                              "outputs.tracker=false", "outputs.shell_impacts=false", "outputs.vibration.enabled=true", "outputs.vibration.psd_segment=1024",
                              "outputs.vibration.ceiling_hz=2000", "outputs.vibration.band_high_hz=1500"});
  LateAngles late;
  RunOptions ro;
  ro.out_dir = dir;
  ro.extra_observers = {&late};
  const RunOutcome out = run_scene(s, ro);
  REQUIRE_FALSE(out.partial);
  REQUIRE(fs::exists(fs::path(dir) / "shell_vibration.gp"));
  const std::string gp = millsim::test::slurp(dir + "/shell_vibration.gp");
  CHECK(gp.find("θ_B (median) 123.4°") != std::string::npos);
  CHECK(gp.find("shell-impact peak 234.5°") != std::string::npos);
  fs::remove_all(dir);
}
