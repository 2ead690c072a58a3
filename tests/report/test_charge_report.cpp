// print_charge_report (report/charge_report.h): the lines of a hand-made report, numbers worked by hand
// (slice share, mass off the target in %, the coal line or its absence, the static bed, the settling
// time); and the report of a charge built for a tiny mill, whose counts match the particles built.
#include <doctest/doctest.h>

#include <string>

#include "charge/charge.h"
#include "report/charge_report.h"
#include "report/report_helpers.h"
#include "scene/scene_loader.h"

using namespace millsim;

namespace {

/// A 0.5 m x 0.5 m mill, a 0.1 m slice of it, with or without 5 % of coal.
Scene tiny_mill(bool coal) {
  std::string text = R"(
    [run]
    slice_length_m = 0.1
    settle_s = 0.2
    [mill]
    diameter_m = 0.5
    length_m = 0.5
    speed_frac_critical = 0.75
    shell_staves = 36
    stave_thickness_m = 0.03
    [mill.liner]
    lifters = 8
    lifter_height_m = 0.03
    lifter_width_m = 0.03
    [charge]
    ball_load_kg = 95.0
    ball_diameter_min_m = 0.02
    ball_diameter_max_m = 0.03
  )";
  if (coal) text += "[charge.coal]\nfill_pct = 5\nradius_m = 0.008\n";
  return load_scene_text(text, "tiny.toml");
}

std::string report_text(const Scene& s, const ChargeReport& r) {
  return millsim::test::printed_by([&](std::ostream& os) { print_charge_report(os, s, r); });
}

/// The number after `label` on the text's line that holds it (-1 when absent).
long count_after(const std::string& text, const std::string& label) {
  const size_t at = text.find(label);
  return at == std::string::npos ? -1 : std::stol(text.substr(at + label.size()));
}

}  // namespace

TEST_CASE("charge report: a hand-made report's lines" * doctest::test_suite("report")) {
  ChargeReport r;
  r.balls = 12;
  r.ball_mass_kg = 19.19;
  r.ball_target_kg = 19.0;
  r.ball_diameter_mean_m = 0.025;
  r.ball_bulk_m3 = 0.0041;
  r.coal = 30;
  r.coal_mass_kg = 0.5;
  r.coal_target_kg = 0.48;
  r.coal_bulk_m3 = 0.00123;
  r.bed.area_fraction = 0.2;
  r.bed.height_m = 0.12;
  r.bed.surface_z_m = -0.13;
  r.initial_top_z_m = -0.05;
  const std::string bed =
      "  static bed (full mill, fill 5.0 %): 20.0 % of the cross-section, height CH = 0.120 m, surface z = -0.130 m\n"
      "  loose initial packing reaches z = -0.050 m; it settles for 0.20 s before the drum turns\n";
  CHECK(report_text(tiny_mill(true), r) ==
        "charge of a 0.100 m slice of the 0.50 m mill (share 0.2000):\n"
        "  balls: 12, mass 19.19 kg (target 19.00 kg, +1.00 %), mean diameter 0.0250 m, bulk volume 0.0041 m^3\n"
        "  coal: 30 particles of r = 0.0080 m, mass 0.50 kg (target 0.48 kg), bulk volume 0.0012 m^3\n" +
            bed);
  // Without [charge.coal]: the coal line says so and the bed's fill is 0.
  r.ball_mass_kg = 18.81;  // 1 % short
  const std::string t = report_text(tiny_mill(false), r);
  CHECK(t.find("(target 19.00 kg, -1.00 %)") != std::string::npos);
  CHECK(t.find("\n  coal: none (the scene has no [charge.coal] section)\n  static bed (full mill, fill 0.0 %): ") != std::string::npos);
}

TEST_CASE("charge report: a built charge of a tiny mill, counts as built" * doctest::test_suite("report")) {
  const Scene s = tiny_mill(true);
  const Charge c = build_charge(s);
  long balls = 0, coal = 0;
  for (const auto& p : c.particles) (p.species == Species::Ball ? balls : coal) += 1;
  REQUIRE(balls > 0);
  REQUIRE(coal > 0);
  const std::string t = report_text(s, c.report);
  CHECK(t.rfind("charge of a 0.100 m slice of the 0.50 m mill (share 0.2000):\n", 0) == 0);
  CHECK(count_after(t, "  balls: ") == balls);
  CHECK(count_after(t, "  coal: ") == coal);
  // 95 kg x 0.1 / 0.5 of balls in the slice.
  CHECK(t.find("(target 19.00 kg, ") != std::string::npos);
  CHECK(t.find("static bed (full mill, fill 5.0 %)") != std::string::npos);
  CHECK(t.find("it settles for 0.20 s before the drum turns\n") != std::string::npos);
}
