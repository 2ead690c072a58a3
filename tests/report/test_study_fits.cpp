// The study's trends with lack of fit: the toe-side theta_B line, and the slope stated with both errors.
#include <doctest/doctest.h>

#include "report/study_report.h"

using namespace millsim;

namespace {

StudyCase toe_case(double fill, double median, double se) {
  StudyCase c;
  c.fill_pct = fill;
  auto& t = c.landings.classes[size_t(LandingClass::Toe)];
  t.count = 100;
  t.median_deg = median;
  t.median_se_deg = se;
  return c;
}

}  // namespace

TEST_SUITE("report") {
  TEST_CASE("theta_b_toe_fit: points off their line scale the slope's error by sqrt(chi2/dof), and both errors are stated") {
    // On a line within their errors: chi2/dof < 1, no scaling.
    std::vector<StudyCase> on{toe_case(0, 331.5, 0.3), toe_case(5, 330.8, 0.3), toe_case(10, 330.0, 0.3), toe_case(15, 329.3, 0.3)};
    const LinearFit a = theta_b_toe_fit(on);
    REQUIRE(a.ok);
    CHECK(a.b == doctest::Approx(-0.148).epsilon(0.01));
    CHECK(a.slope_se() == doctest::Approx(a.slope_se_unscaled()));
    // The same errors, scattered 2 deg about the line: the error grows by sqrt(chi2 / 2).
    std::vector<StudyCase> off{toe_case(0, 331.5, 0.3), toe_case(5, 333.0, 0.3), toe_case(10, 328.0, 0.3), toe_case(15, 329.3, 0.3)};
    const LinearFit b = theta_b_toe_fit(off);
    REQUIRE(b.ok);
    CHECK(b.chi2_per_dof() > 10);
    CHECK(b.slope_se() == doctest::Approx(b.slope_se_unscaled() * std::sqrt(b.chi2_per_dof())));
    const std::string s = slope_with_errors(b);
    CHECK(s.find("chi2/dof") != std::string::npos);
    CHECK(s.find("own errors alone") != std::string::npos);
    // A fill level without toe-side landings: no line.
    off[2].landings.classes[size_t(LandingClass::Toe)].count = 0;
    CHECK_FALSE(theta_b_toe_fit(off).ok);
    // Two points: no lack of fit to judge.
    const LinearFit two = theta_b_toe_fit({toe_case(0, 331.5, 0.3), toe_case(15, 329.3, 0.3)});
    CHECK(std::isnan(two.chi2_per_dof()));
    CHECK(slope_with_errors(two).find("two points") != std::string::npos);
  }
}
