#include "run/calibration.h"

#include <cmath>
#include <map>

#include "scene/shell_angle.h"
#include "util/format.h"

namespace millsim {
const std::vector<std::string>& calibration_readings() {
  static const std::vector<std::string> r = {"theta_B", "charge_peak", "shell_peak", "sensor_peak", "vibration_peak", "vibration4_peak", "power"};
  return r;
}

std::string calibration_readings_text() {
  std::string t;
  for (const auto& r : calibration_readings()) t += (t.empty() ? "" : ", ") + r;
  return t;
}

const char* reading_unit(const std::string& r) { return r == "power" ? "kW" : "deg"; }

Reading read_reading(const Measurements& s, const std::string& r) {
  static const std::map<std::string, const char*> kMeasurement = {{"theta_B", "theta_B_median_deg"},
                                                                  {"charge_peak", "theta_peak_charge_deg"},
                                                                  {"shell_peak", "theta_peak_shell_deg"},
                                                                  {"sensor_peak", "theta_peak_sensor_deg"},
                                                                  {"vibration_peak", "theta_peak_vibration_deg"},
                                                                  {"vibration4_peak", "theta_peak_vibration4_deg"},
                                                                  {"power", "power_kW_full_mill"}};
  Reading out;
  const auto it = kMeasurement.find(r);
  if (it == kMeasurement.end()) return out;
  out.value = s.number(it->second);
  out.se = s.se(it->second);
  if (r != "power") out.value = shell_theta_unwrapped_deg(out.value);  // as the tracker's statistics
  return out;
}

nlohmann::json to_json(const LinearFit& f) {
  return {{"ok", f.ok},       {"n", f.n},           {"a", f.a},       {"b", f.b},        {"var_a", f.var_a},
          {"var_b", f.var_b}, {"cov_ab", f.cov_ab}, {"chi2", f.chi2}, {"scale", f.scale}};
}

LinearFit line_fit_from_json(const JsonField& j) {
  LinearFit f;
  f.ok = j.at("ok").boolean();
  f.n = int(j.at("n").integer(0, 1000000));
  for (auto [k, v] :
       {std::pair{"a", &f.a}, {"b", &f.b}, {"var_a", &f.var_a}, {"var_b", &f.var_b}, {"cov_ab", &f.cov_ab}, {"chi2", &f.chi2}, {"scale", &f.scale}})
    *v = j.at(k).number_or_nan();
  if (!f.ok) return f;
  for (auto [k, v] : {std::pair{"a", f.a}, {"b", f.b}, {"cov_ab", f.cov_ab}})
    if (!std::isfinite(v)) j.at(k).fail("not a finite number in a line marked ok", "a finite number");
  for (auto [k, v] : {std::pair{"var_a", f.var_a}, {"var_b", f.var_b}})
    if (!(v >= 0) || !std::isfinite(v)) j.at(k).fail(format_number("%g", v, "null") + " is not a variance", "a finite value >= 0");
  if (f.cov_ab * f.cov_ab > f.var_a * f.var_b * (1 + 1e-9) + 1e-300)
    j.at("cov_ab").fail("|cov_ab| exceeds sqrt(var_a var_b): not a covariance", "cov_ab^2 <= var_a var_b");
  if (!(f.scale >= 1) || !std::isfinite(f.scale)) j.at("scale").fail("the scale must be >= 1", "max(1, chi2 / dof)");
  if (f.n < 2) j.at("n").fail("a line through fewer than 2 points marked ok", "n >= 2");
  return f;
}

FillEstimate estimate_fill(const LinearFit& f, double value, double value_se) {
  FillEstimate e;
  if (!f.ok || f.b == 0 || !std::isfinite(value)) return e;
  e.ok = true;
  e.resolved = std::abs(f.b) > 2 * std::sqrt(f.var_b);
  e.fill_pct = (value - f.a) / f.b;
  // d fill / d value = 1/b, d fill / d a = -1/b, d fill / d b = -fill/b.
  const double s2 = (std::isfinite(value_se) ? value_se * value_se : 0.0) + f.var_a + e.fill_pct * e.fill_pct * f.var_b + 2 * e.fill_pct * f.cov_ab;
  e.sd_pct = std::sqrt(std::max(0.0, s2)) / std::abs(f.b);
  e.lo_pct = e.fill_pct - 1.96 * e.sd_pct;
  e.hi_pct = e.fill_pct + 1.96 * e.sd_pct;
  return e;
}

}  // namespace millsim
