// The shell's modal model (observe/shell_modes.h): frequencies, the exact update, static deflection, reciprocity.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "observe/shell_modes.h"
#include "util/error.h"

using namespace millsim;

namespace {

constexpr double kPi = std::numbers::pi;

/// Modal forces of a radial point load P (N, outward) at (x, phi).
std::vector<double> point_load(const ShellModes& sm, double P, double x, double phi) {
  std::vector<double> f;
  for (const auto& m : sm.modes()) f.push_back(P * ShellModes::shape(m, sm.structure().length_m, x, phi));
  return f;
}

}  // namespace

TEST_SUITE("vibration") {
  TEST_CASE("Donnell's frequencies: the long-shell limit is the ring's bending frequency, the short one the plate's") {
    ShellStructure s;
    s.added_mass_kg_m2 = 0;
    const double D = s.modulus_Pa / (s.density_kg_m3 * (1 - s.poisson * s.poisson));
    const double a = s.radius_m, h = s.thickness_m;
    // lam -> 0 (a very long shell, m = 1): omega^2 -> E h^2 n^4 / (12 rho (1 - nu^2) a^4), Donnell's ring.
    ShellStructure lng = s;
    lng.length_m = 1e4;
    for (int n : {4, 8}) {
      const double ring = std::sqrt(D * h * h / 12) * n * n / (a * a);
      CHECK(ShellModes::donnell_omega(lng, 1, n) == doctest::Approx(ring).epsilon(1e-4));
    }
    // A flat strip (a -> infinity at fixed L, n = 0): omega = (m pi / L)^2 sqrt(E h^2 / (12 rho (1 - nu^2))), a plate's.
    ShellStructure flat = s;
    flat.radius_m = 1e5;
    flat.thickness_m = 0.035;
    const double plate = std::pow(kPi / flat.length_m, 2) * std::sqrt(D * flat.thickness_m * flat.thickness_m / 12);
    CHECK(ShellModes::donnell_omega(flat, 1, 0) == doctest::Approx(plate).epsilon(1e-3));
    // Added mass lowers every frequency by sqrt(rho h / mu).
    ShellStructure heavy = s;
    heavy.added_mass_kg_m2 = s.density_kg_m3 * s.thickness_m;  // doubles the areal mass
    CHECK(ShellModes::donnell_omega(heavy, 3, 7) == doctest::Approx(ShellModes::donnell_omega(s, 3, 7) / std::sqrt(2.0)));
  }

  TEST_CASE("every mode below the ceiling is kept, none above, both orientations for n >= 1") {
    ShellStructure s;
    s.ceiling_hz = 300;
    const ShellModes sm(s);
    int kept = 0;
    for (int m = 1; m <= 60; ++m)
      for (int n = 0; n <= 80; ++n)
        if (ShellModes::donnell_omega(s, m, n) <= 2 * kPi * s.ceiling_hz) kept += n == 0 ? 1 : 2;
    CHECK(kept == static_cast<int>(sm.modes().size()));
    for (const auto& m : sm.modes()) CHECK(m.omega_rad_s <= 2 * kPi * s.ceiling_hz);
    MESSAGE(sm.modes().size(), " modes below 300 Hz, m <= ", sm.max_m(), ", n <= ", sm.max_n());
    CHECK_THROWS_AS(ShellModes([&] { ShellStructure t = s; t.ceiling_hz = 1; return t; }()), InputError);
    CHECK_THROWS_AS(ShellModes([&] { ShellStructure t = s; t.thickness_m = 0.5; return t; }()), InputError);
  }

  TEST_CASE("an impulse rings at the damped modal frequency and decays at the set damping") {
    ShellStructure s;
    s.damping_ratio = 0.01;
    s.ceiling_hz = 31;  // the (1, 3) pair alone (29.4 Hz), cos and sin
    const ShellModes sm(s);
    REQUIRE(sm.modes().size() == 2);
    const double w = sm.modes()[0].omega_rad_s;
    const double dt = 1e-4;
    ModalResponse r(sm, dt);
    const double x = 3.0, phi = 0.3;
    r.step(point_load(sm, 1000.0 / dt, x, phi));  // an impulse of 1000 N s
    std::vector<double> z(static_cast<size_t>(1.0 / dt));
    const std::vector<double> none(sm.modes().size(), 0.0);
    for (double& v : z) {
      r.step(none);
      v = r.radial_displacement_m(x, phi);
    }
    // Upward zero crossings (interpolated) give the damped period; successive maxima the log decrement.
    std::vector<double> up, peaks;
    for (size_t i = 1; i + 1 < z.size(); ++i) {
      if (z[i - 1] < 0 && z[i] >= 0) up.push_back((i - 1 + z[i - 1] / (z[i - 1] - z[i])) * dt);
      if (z[i] > z[i - 1] && z[i] >= z[i + 1] && z[i] > 0) peaks.push_back(z[i]);
    }
    REQUIRE(up.size() > 10);
    const double period = (up.back() - up.front()) / (up.size() - 1);
    const double wd = w * std::sqrt(1 - s.damping_ratio * s.damping_ratio);
    CHECK(2 * kPi / period == doctest::Approx(wd).epsilon(1e-4));
    const double delta = std::log(peaks.front() / peaks.back()) / (peaks.size() - 1);
    CHECK(delta / std::sqrt(4 * kPi * kPi + delta * delta) == doctest::Approx(s.damping_ratio).epsilon(2e-3));
  }

  TEST_CASE("the exact update does not depend on the sample interval for a constant force") {
    ShellStructure s;
    s.ceiling_hz = 200;
    const ShellModes sm(s);
    const auto f = point_load(sm, 5e4, 2.5, 1.0);
    ModalResponse a(sm, 1e-4), b(sm, 1e-3);
    for (int i = 0; i < 500; ++i) a.step(f);
    for (int i = 0; i < 50; ++i) b.step(f);
    for (double x : {1.0, 3.0})
      for (double phi : {0.0, 1.0, 2.5}) CHECK(a.radial_displacement_m(x, phi) == doctest::Approx(b.radial_displacement_m(x, phi)).epsilon(1e-9));
  }

  TEST_CASE("a static point load settles to the modal sum's deflection, which converges with the number of modes") {
    const double P = 1e5, x = 3.0, phi = 0.0;
    std::vector<double> w;
    for (double ceiling : {500.0, 1000.0, 2000.0, 4000.0}) {
      ShellStructure s;
      s.ceiling_hz = ceiling;
      s.damping_ratio = 0.5;  // settles within a few periods of the lowest mode
      const ShellModes sm(s);
      const auto f = point_load(sm, P, x, phi);
      double modal = 0;
      for (size_t i = 0; i < sm.modes().size(); ++i)
        modal += f[i] / (sm.modes()[i].mass_kg * std::pow(sm.modes()[i].omega_rad_s, 2)) * ShellModes::shape(sm.modes()[i], s.length_m, x, phi);
      ModalResponse r(sm, 1e-3);
      for (int i = 0; i < 2000; ++i) r.step(f);
      CHECK(r.radial_displacement_m(x, phi) == doctest::Approx(modal).epsilon(1e-6));
      CHECK(std::abs(r.radial_acceleration_m_s2(x, phi)) < 1e-9);
      w.push_back(modal);
      MESSAGE("ceiling ", ceiling, " Hz: ", sm.modes().size(), " modes, deflection under the load ", modal * 1e6, " um");
    }
    CHECK(w[0] > 0);
    // Each doubling of the ceiling changes the deflection less than the one before.
    CHECK(std::abs(w[3] - w[2]) < std::abs(w[2] - w[1]));
    CHECK(std::abs(w[2] - w[1]) < std::abs(w[1] - w[0]));
    CHECK(std::abs(w[3] - w[2]) < 0.1 * w[3]);
  }

  TEST_CASE("reciprocity: the response at A to a load at B is the response at B to the same load at A") {
    ShellStructure s;
    s.ceiling_hz = 800;
    const ShellModes sm(s);
    const double xa = 2.2, pa = 0.4, xb = 3.9, pb = 2.9;
    ModalResponse ra(sm, 2e-4), rb(sm, 2e-4);
    const std::vector<double> none(sm.modes().size(), 0.0);
    ra.step(point_load(sm, 1e6, xb, pb));
    rb.step(point_load(sm, 1e6, xa, pa));
    double worst = 0, scale = 0;
    for (int i = 0; i < 400; ++i) {
      ra.step(none), rb.step(none);
      const double u = ra.radial_acceleration_m_s2(xa, pa), v = rb.radial_acceleration_m_s2(xb, pb);
      worst = std::max(worst, std::abs(u - v));
      scale = std::max(scale, std::abs(u));
    }
    CHECK(scale > 0);
    CHECK(worst <= 1e-9 * scale);
  }
}
