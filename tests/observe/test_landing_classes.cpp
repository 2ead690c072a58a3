// B decomposed: the landings split into toe side, past C and rising side (observe/landing_classes.h), with
// known fractions, medians and modes.
#include <doctest/doctest.h>

#include <random>

#include "observe/landing_classes.h"

using namespace millsim;

namespace {

Flight landing(double theta_b_deg, double detach_deg, bool below = true) {
  Flight f;
  f.theta_B_deg = theta_b_deg;
  f.detach_theta_deg = detach_deg;
  f.lands_below_axis = below;
  return f;
}

}  // namespace

TEST_SUITE("tracker") {
  TEST_CASE("landing classes: the boundaries at C and 30 deg past it, on the tracker's branch") {
    CHECK(landing_class(331.7) == LandingClass::Toe);
    CHECK(landing_class(359.9) == LandingClass::Toe);
    CHECK(landing_class(360.0) == LandingClass::PastC);
    CHECK(landing_class(389.9) == LandingClass::PastC);
    CHECK(landing_class(390.0) == LandingClass::Rising);
    CHECK(landing_class(449.0) == LandingClass::Rising);
    CHECK(std::string(landing_class_name(LandingClass::PastC)) == "past_c");
  }

  TEST_CASE("split_landings: fractions, medians and modes of each class, the detachment quartiles of every flight") {
    std::vector<Flight> fl;
    for (int k = 0; k < 10; ++k) fl.push_back(landing(325.0 + k, 120.0 + k));  // toe side: 325..334, median 329.5
    for (int k = 0; k < 5; ++k) fl.push_back(landing(5.0, 100.0));              // 5 deg past C (stored 5, 365 on the branch)
    for (int k = 0; k < 5; ++k) fl.push_back(landing(40.0 + k, 350.0));         // the rising side; detached at -10 deg
    fl.push_back(landing(300.0, 130.0, false));                                 // met the stream above the axis: no landing
    fl.push_back(landing(300.0, 130.0, false));
    const LandingSplit s = split_landings(fl);
    CHECK(s.flights == 22);
    CHECK(s.landings == 20);
    const auto& toe = s.classes[size_t(LandingClass::Toe)];
    const auto& past = s.classes[size_t(LandingClass::PastC)];
    const auto& rising = s.classes[size_t(LandingClass::Rising)];
    CHECK(toe.count == 10);
    CHECK(toe.fraction == doctest::Approx(0.5));
    CHECK(toe.fraction_se == doctest::Approx(std::sqrt(0.25 / 20)));
    CHECK(toe.median_deg == doctest::Approx(329.5));
    CHECK(past.fraction == doctest::Approx(0.25));
    CHECK(past.median_deg == doctest::Approx(365.0));
    CHECK(past.mode_deg == doctest::Approx(365.0).epsilon(1e-3));
    CHECK(rising.median_deg == doctest::Approx(402.0));
    // Detachment on [-90, 270): 350 deg reads -10 and sorts below the rest (read as 350, the lower quartile
    // would be 120.25 and the median 125.5).
    CHECK(s.detach_q1_deg == doctest::Approx(100.0));
    CHECK(s.detach_median_deg == doctest::Approx(120.5));
    CHECK(s.detach_q3_deg == doctest::Approx(125.75));
    Measurements m;
    put_landing_split(m, s);
    CHECK(m.number("theta_B_past_c_median_deg") == doctest::Approx(5.0));  // summaries wrap angles to [0, 360)
    CHECK(m.number("theta_B_toe_fraction") == doctest::Approx(0.5));
    CHECK(m.samples("theta_B_toe_median_deg") == 10);
    CHECK(m.number("detach_theta_q1_deg") == doctest::Approx(100.0));
  }

  TEST_CASE("angle_mode_deg finds the taller of two peaks, to the 0.1 deg grid") {
    std::mt19937_64 g(11);
    std::normal_distribution<double> a(327.5, 1.5), b(334.6, 1.5);
    std::vector<double> v;
    for (int k = 0; k < 600; ++k) v.push_back(a(g));
    for (int k = 0; k < 300; ++k) v.push_back(b(g));
    CHECK(angle_mode_deg(v, kLandingModeBandwidthDeg) == doctest::Approx(327.5).epsilon(0.5 / 327.5));
    CHECK(std::isnan(angle_mode_deg({}, 2.0)));
    CHECK(angle_mode_deg({331.0}, 2.0) == doctest::Approx(331.05));
  }
}
