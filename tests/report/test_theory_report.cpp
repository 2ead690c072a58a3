// The theory's table (report/theory_report.h, report/theory_fill_table.h) on the paper's mill
// (scenes/paper/mill.toml: R = 1.75 m at 17.57 r/min): the rounding option and its refusal, the rows of a
// couple of fill levels, the printed layout (the heading with cos(alpha), alpha, G and vG worked by hand, a
// hand-made row, a row that lands on the shell), the fills and gravity refused naming the option or key,
// and what report_theory prints and writes.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "cli_helpers.h"
#include "report/theory_fill_table.h"
#include "report/report_helpers.h"
#include "report/theory_report.h"
#include "scene/scene_loader.h"
#include "util/error.h"
#include "util/plot.h"

using namespace millsim;
using millsim::test::lines_of;

namespace {

Scene paper_mill(const std::vector<std::string>& sets = {}) { return load_scene(MILLSIM_SCENES_DIR "/paper/mill.toml", sets); }

std::string printed(const std::vector<TheoryPoint>& rows, CosAlphaRounding r) {
  return millsim::test::printed_by([&](std::ostream& os) { print_theory_table(os, rows, r); });
}

std::vector<std::string> words_of(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string error_of_fills(const Scene& s, const std::vector<double>& fills) {
  try {
    check_theory_fills(s, fills, "--fills");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* const kColumns =
    "theta: shell angle of B from the bottom point C, in the direction of rotation (deg)\n"
    " fill %  bed CH m  surface z m      D_y      D_z      B_y      B_z  theta deg  flight s  impact m/s\n";

}  // namespace

TEST_CASE("theory: the cos(alpha) rounding option" * doctest::test_suite("report")) {
  CHECK(parse_cos_alpha_rounding("exact", "--cos-alpha") == CosAlphaRounding::Exact);
  CHECK(parse_cos_alpha_rounding("paper", "--cos-alpha") == CosAlphaRounding::Paper);
  CHECK_THROWS_WITH_AS(parse_cos_alpha_rounding("Paper", "--cos-alpha"), "--cos-alpha: 'Paper' is not allowed; allowed: exact, paper", InputError);
  CHECK_THROWS_WITH_AS(parse_cos_alpha_rounding("", "--rounding"), "--rounding: '' is not allowed; allowed: exact, paper", InputError);
}

TEST_CASE("theory: the table of the 5 % and 15 % fills, printed" * doctest::test_suite("report")) {
  const Scene s = paper_mill();
  const auto rows = theory_table(s, {5, 15}, CosAlphaRounding::Paper);
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].fill_pct == 5.0);
  CHECK(rows[1].fill_pct == 15.0);
  CHECK(std::abs(rows[1].theta_deg - 331.7) <= 0.1);  // the paper's 15 % row
  CHECK(rows[0].theta_deg > rows[1].theta_deg);       // theta falls as the fill rises
  const auto lines = lines_of(printed(rows, CosAlphaRounding::Paper));
  REQUIRE(lines.size() == 5);
  // cos(alpha) = 0.60, alpha = acos 0.6 = 53.13 deg; G = R (-sin, cos) = (-1.400, 1.050) m; |vG| = omega R
  // = 1.8399 x 1.75 = 3.220 m/s along (cos, sin) = (0.6, 0.8).
  CHECK(lines[0] ==
        "cos(alpha) = 0.6000 (rounded to 0.01 as in the paper), alpha = 53.13 deg from the upward vertical, G = (-1.400, 1.050) m, "
        "vG = (1.932, 2.576) m/s");
  CHECK(lines[1] + "\n" + lines[2] + "\n" == kColumns);
  const auto w5 = words_of(lines[3]), w15 = words_of(lines[4]);
  REQUIRE(w5.size() == 10);
  REQUIRE(w15.size() == 10);
  CHECK(w5[0] == "5.0");
  CHECK(w15[0] == "15.0");
  // The paper's 15 % row: D = (0.35, -0.65), B = (0.83, -1.54), theta 331.7. The bed surface column is the
  // exact one (-0.649 m, as in the exact model); D's z is the paper's rounding of it.
  CHECK(w15[2] == "-0.649");
  CHECK(w15[3].rfind("0.35", 0) == 0);
  CHECK(w15[4] == "-0.650");
  CHECK(w15[5].rfind("0.83", 0) == 0);
  CHECK(w15[6].rfind("-1.54", 0) == 0);
  CHECK(w15[7].rfind("331.", 0) == 0);
  // B lies on the shell at the printed precision.
  CHECK(std::hypot(std::stod(w5[5]), std::stod(w5[6])) == doctest::Approx(1.75).epsilon(1e-3));
  // With the exact cos(alpha) = omega^2 R / g = 1.83993^2 x 1.75 / 9.81 = 0.6039, alpha = 52.85 deg.
  const std::string exact = printed(theory_table(s, {15}, CosAlphaRounding::Exact), CosAlphaRounding::Exact);
  CHECK(exact.rfind("cos(alpha) = 0.6039 (exact omega^2 R / g), alpha = 52.85 deg from the upward vertical, ", 0) == 0);
}

TEST_CASE("theory: the printed row layout of hand-made points" * doctest::test_suite("report")) {
  TheoryPoint p;
  p.fill_pct = 12.5;
  p.bed.height_m = 1.0;
  p.bed.surface_z_m = -0.75;
  p.cos_alpha = 0.5;
  p.alpha_deg = 60;
  p.G = {-1.5, 0.866};
  p.vG = {1.25, 2.5};
  p.D = {0.25, -0.75};
  p.B = {0.5, -1.625};
  p.theta_deg = 342.876;
  p.flight_time_s = 1.0624;
  p.impact_speed_m_s = 7.5;
  TheoryPoint shell = p;
  shell.fill_pct = 0;
  shell.lands_on_bed = false;
  CHECK(printed({p, shell}, CosAlphaRounding::Exact) ==
        std::string("cos(alpha) = 0.5000 (exact omega^2 R / g), alpha = 60.00 deg from the upward vertical, G = (-1.500, 0.866) m, vG = (1.250, "
                    "2.500) m/s\n") +
            kColumns +
            "   12.5     1.000       -0.750    0.250   -0.750    0.500   -1.625     342.88     1.062       7.500\n"
            "    0.0     1.000       -0.750    0.250   -0.750    0.500   -1.625     342.88     1.062       7.500  (lands on the shell)\n");
  // No rows: the column heading alone, no cos(alpha) line.
  CHECK(printed({}, CosAlphaRounding::Paper) == kColumns);
}

TEST_CASE("theory: fills beyond the axis, negative fills and no gravity are refused" * doctest::test_suite("report")) {
  const Scene s = paper_mill();
  // The bed surface reaches the axis when balls and coal fill half the mill: (pi R^2 L / 2 - V_ball) /
  // (pi R^2 L - V_ball) with V_ball = 38000 / (7800 x 0.6) m^3: 41.816 %.
  CHECK(error_of_fills(s, {0, 5, 15, 41.8}) == "");
  CHECK(error_of_fills(s, {5, 41.9}) == "--fills: 41.900000 % is out of range; allowed: 0 <= fill <= 41.816033 % (bed surface below the mill axis)");
  CHECK(error_of_fills(s, {-1}).rfind("--fills: -1.000000 % is out of range; allowed: 0 <= fill <= 41.8", 0) == 0);
  CHECK(error_of_fills(s, {NAN}).rfind("--fills: nan % is out of range", 0) == 0);
  const std::string g = error_of_fills(paper_mill({"run.gravity_m_s2=0"}), {5});
  CHECK(g.find("run.gravity_m_s2: 0.000000 m/s^2 gives the theory no flight; allowed: a gravity > 0 m/s^2 for millsim theory") != std::string::npos);
}

TEST_CASE("theory: report_theory prints the mill and the table and writes theory.csv and the curve" * doctest::test_suite("report")) {
  if (!gnuplot_available()) {
    MESSAGE("gnuplot is not on PATH: report_theory's figure cannot be made; skipped");
    return;
  }
  const Scene s = paper_mill();
  const std::string dir = millsim::test::temp_dir("theory_report") + "/out";  // made by report_theory
  std::ostringstream out;
  report_theory(s, {5, 15}, CosAlphaRounding::Paper, dir, out);
  const auto lines = lines_of(out.str());
  REQUIRE(lines.size() == 7);
  CHECK(lines[0].rfind("millsim theory: scene " + s.source_path + ", R = 1.75 m, omega = 1.83993 rad/s (77.7", 0) == 0);
  CHECK(lines[1].rfind("cos(alpha) = 0.6000 (rounded to 0.01 as in the paper)", 0) == 0);
  CHECK(lines[6] == "wrote " + dir + "/theory.csv, " + dir + "/fig3_theta_theory.png");
  const auto csv = lines_of(millsim::test::slurp(dir + "/theory.csv"));
  REQUIRE(csv.size() == 3);
  CHECK(csv[0] == kTheoryCsvHeader);
  CHECK(csv[1].rfind("5,", 0) == 0);
  CHECK(csv[2].rfind("15,", 0) == 0);
  // The curve: 0 to 41.5 % (the last 0.5 % step below the axis at 41.8 %), 84 points, theta falling.
  const auto curve = lines_of(millsim::test::slurp(dir + "/theory_curve.csv"));
  REQUIRE(curve.size() == 85);
  CHECK(curve[0] == "fill_pct,theta_B_deg");
  CHECK(curve[1].rfind("0,", 0) == 0);
  CHECK(curve[2].rfind("0.5,", 0) == 0);
  CHECK(curve[84].rfind("41.5,", 0) == 0);
  CHECK(std::stod(curve[1].substr(2)) > std::stod(curve[84].substr(5)));
  CHECK(std::filesystem::exists(dir + "/fig3_theta_theory.png"));
  std::filesystem::remove_all(std::filesystem::path(dir).parent_path());
}
