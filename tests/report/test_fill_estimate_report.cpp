// CalibrationFile (report/fill_estimate_report.h) on a calibration.json written by hand: the heading, the
// estimate of a value between two calibration points through the line (fill, 95 % interval, the typical
// standard error when none is given, an angle below 90 deg taken a turn on, an unresolved slope, a reading
// without a line), the estimates of a run's summary.json, and the refusals naming the file or the option.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_helpers.h"
#include "report/fill_estimate_report.h"
#include "report/report_helpers.h"
#include "util/error.h"

using namespace millsim;
using nlohmann::json;

namespace {

json line_json(double a, double b, double var_a, double var_b) {
  return {{"ok", true}, {"n", 4}, {"a", a}, {"b", b}, {"var_a", var_a}, {"var_b", var_b}, {"cov_ab", 0.0}, {"chi2", 0.0}, {"scale", 1.0}};
}

/// Lines worked by hand: theta_B = 340 - 2 fill (through (5 %, 330) and (15 %, 310)); shell_peak = 380 -
/// 2 fill; vibration_peak with a slope within 2 se of 0; charge_peak without a line; power = 500 + 4 fill kW.
json calibration_json() {
  json j;
  j["scene"] = "paper";
  j["engine"] = "dem";
  j["fills_pct"] = {0, 5, 10, 15};
  j["readings"]["theta_B"] = {{"unit", "deg"}, {"fit", line_json(340, -2, 0, 0)}, {"typical_se", 1.0}};
  j["readings"]["shell_peak"] = {{"unit", "deg"}, {"fit", line_json(380, -2, 0, 0)}, {"typical_se", 1.0}};
  j["readings"]["vibration_peak"] = {{"unit", "deg"}, {"fit", line_json(340, -2, 0, 4)}, {"typical_se", 2.0}};
  j["readings"]["charge_peak"] = {{"unit", "deg"},
                                  {"fit", {{"ok", false}, {"n", 1}, {"a", nullptr}, {"b", nullptr}, {"var_a", nullptr},
                                           {"var_b", nullptr}, {"cov_ab", nullptr}, {"chi2", nullptr}, {"scale", nullptr}}},
                                  {"typical_se", nullptr}};
  j["readings"]["power"] = {{"unit", "kW"}, {"fit", line_json(500, 4, 0, 0)}, {"typical_se", nullptr}};
  return j;
}

/// A fresh directory `name` holding calibration.json with `text`.
std::string calibration_dir(const std::string& name, const std::string& text) {
  const std::string dir = millsim::test::temp_dir(name);
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/calibration.json") << text;
  return dir;
}

std::string error_of(const std::string& dir) {
  try {
    CalibrationFile c(dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("CalibrationFile: heading and the estimate between two calibration points" * doctest::test_suite("report")) {
  const std::string dir = calibration_dir("estimate", calibration_json().dump(2));
  const CalibrationFile c(dir);
  CHECK(millsim::test::printed_by([&](std::ostream& os) { c.print_heading(os); }) == "calibration: paper (dem), fills 0 5 10 15 %\n");
  // 320 deg lies half-way between the 5 % and 15 % points: fill 10 %, sd = se / |b| = 1 %, 10 -+ 1.96.
  CHECK(c.estimate_line("theta_B", 320, 2.0) == "theta_B = 320.00 deg (se 2.00): fill 10.0 %, 95 % interval [8.0, 12.0] %");
  // No se given: the calibration's typical one (1 deg, sd 0.5 %).
  CHECK(c.estimate_line("theta_B", 320, std::nullopt) == "theta_B = 320.00 deg (se 1.00): fill 10.0 %, 95 % interval [9.0, 11.0] %");
  // An angle below 90 deg is taken a turn on: 10 deg is estimated as 370 deg, (370 - 380) / -2 = 5 %, and
  // printed as given, in [0, 360) like every angle (so is 370 given as such).
  CHECK(c.estimate_line("shell_peak", 10, 0.0) == "shell_peak = 10.00 deg (se 0.00): fill 5.0 %, 95 % interval [5.0, 5.0] %");
  CHECK(c.estimate_line("shell_peak", 370, 0.0) == "shell_peak = 10.00 deg (se 0.00): fill 5.0 %, 95 % interval [5.0, 5.0] %");
  // The power is never wrapped: 60 kW is (60 - 500) / 4 = -110 %.
  CHECK(c.estimate_line("power", 540, 0.0) == "power = 540.00 kW (se 0.00): fill 10.0 %, 95 % interval [10.0, 10.0] %");
  CHECK(c.estimate_line("power", 60, 0.0).find("fill -110.0 %") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("CalibrationFile: an unresolved slope and a reading without a line say so" * doctest::test_suite("report")) {
  const std::string dir = calibration_dir("unresolved", calibration_json().dump());
  const CalibrationFile c(dir);
  // |b| = 2 is not more than 2 sqrt(var_b) = 4; sd = sqrt(fill^2 var_b) / |b| = 10 %.
  CHECK(c.estimate_line("vibration_peak", 320, 0.0) ==
        "vibration_peak = 320.00 deg (se 0.00): fill 10.0 %, 95 % interval [-9.6, 29.6] % (the calibration's slope is within 2 standard "
        "errors of 0: this reading does not resolve the fill)");
  CHECK(c.estimate_line("charge_peak", 320, 1.0) ==
        "charge_peak = 320.00 deg (se 1.00): no estimate (the calibration has no line for this reading, or the value is missing)");
  std::filesystem::remove_all(dir);
}

TEST_CASE("CalibrationFile: refusals name the option and what is allowed" * doctest::test_suite("report")) {
  const std::string dir = calibration_dir("refusals", calibration_json().dump());
  const CalibrationFile c(dir);
  CHECK_THROWS_WITH_AS(c.estimate_line("theta", 320, 1.0),
                       "--reading: 'theta' is not allowed; allowed: theta_B, charge_peak, shell_peak, sensor_peak, vibration_peak, vibration4_peak, power", InputError);
  CHECK_THROWS_WITH_AS(c.estimate_line("theta_B", NAN, 1.0), doctest::Contains("--theta: not a finite number"), InputError);
  CHECK_THROWS_WITH_AS(c.estimate_line("theta_B", 320, -1.0), doctest::Contains("--se: must be a finite value >= 0"), InputError);
  // The power has no typical se (null): without --se there is none to use.
  CHECK_THROWS_WITH_AS(c.estimate_line("power", 540, std::nullopt),
                       "--se: must be a finite value >= 0 (the calibration gives no typical one)", InputError);
  std::filesystem::remove_all(dir);
}

TEST_CASE("CalibrationFile: a missing, malformed or incomplete file is refused naming it" * doctest::test_suite("report")) {
  const std::string missing = millsim::test::temp_dir("no_calibration");
  const std::string m = error_of(missing);
  CHECK(m.rfind(missing + "/calibration.json: cannot be read", 0) == 0);
  CHECK(m.find("allowed: the --out directory of millsim calibrate") != std::string::npos);

  const std::string bad = calibration_dir("bad_json", "{\"readings\": ");
  const std::string b = error_of(bad);
  CHECK(b.rfind(bad + "/calibration.json: not valid JSON", 0) == 0);

  const std::string none = calibration_dir("no_readings", "{\"scene\": \"paper\"}");
  CHECK(error_of(none) == none + "/calibration.json: readings: missing; allowed: the file as millsim writes it");

  const std::string wrong = calibration_dir("readings_array", "{\"readings\": [1, 2]}");
  CHECK(error_of(wrong).rfind(wrong + "/calibration.json: readings: wrong type", 0) == 0);

  // A line marked ok with a negative variance is refused when it is used, naming the field.
  json j = calibration_json();
  j["readings"]["theta_B"]["fit"]["var_b"] = -1.0;
  const std::string neg = calibration_dir("negative_variance", j.dump());
  const CalibrationFile c(neg);
  CHECK_THROWS_WITH_AS(c.estimate_line("theta_B", 320, 1.0), doctest::Contains((neg + "/calibration.json: readings.theta_B.fit.var_b: -1 is not a variance").c_str()),
                       InputError);
  for (const auto& d : {bad, none, wrong, neg}) std::filesystem::remove_all(d);
}

TEST_CASE("CalibrationFile: the estimates of every reading of a run's summary.json" * doctest::test_suite("report")) {
  const std::string dir = calibration_dir("run_estimates", calibration_json().dump());
  const std::string run = dir + "/run";
  std::filesystem::create_directories(run);
  Measurements s;
  s.put_text("scene", "fill10");
  s.put_number("theta_B_median_deg", 320, 2.0);
  s.put_number("power_kW_full_mill", 540, 4.0);
  std::ofstream(run + "/summary.json") << s.to_json().dump(2);
  const std::string out = millsim::test::printed_by([&](std::ostream& os) { CalibrationFile(dir).print_run_estimates(run, os); });
  const std::string no = ": no estimate (the calibration has no line for this reading, or the value is missing)\n";
  CHECK(out == "run: " + run + " (scene fill10)\n" +
                         "  theta_B = 320.00 deg (se 2.00): fill 10.0 %, 95 % interval [8.0, 12.0] %\n"
                         "  charge_peak = n/a deg (se n/a)" + no +
                         "  shell_peak = n/a deg (se n/a)" + no +
                         "  vibration_peak = n/a deg (se n/a)" + no +
                         "  power = 540.00 kW (se 4.00): fill 10.0 %, 95 % interval [8.0, 12.0] %\n");
  // A calibration made before a reading existed (no vibration_peak line): that reading is left out, the others read.
  json old = calibration_json();
  old["readings"].erase("vibration_peak");
  const std::string old_dir = calibration_dir("run_estimates_old", old.dump());
  const std::string out_old = millsim::test::printed_by([&](std::ostream& os) { CalibrationFile(old_dir).print_run_estimates(run, os); });
  CHECK(out_old.find("vibration_peak") == std::string::npos);
  CHECK(out_old.find("  power = 540.00 kW") != std::string::npos);
  std::filesystem::remove_all(old_dir);
  std::filesystem::remove_all(dir);
}
