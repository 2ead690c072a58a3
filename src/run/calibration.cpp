#include "run/calibration.h"

#include <cmath>

#include "util/format.h"

namespace millsim {
namespace {

/// A summary field: NaN when absent or null (a run that does not give it); any other type is refused.
double num(const JsonField& j, const char* key) { return j.has(key) ? j.at(key).number_or_nan() : NAN; }
/// Angles into [90, 450), as the tracker does: the impacts lie on the falling side and just past C.
double unwrap(double deg) {
  if (!std::isfinite(deg)) return deg;
  double t = std::fmod(deg, 360.0);
  if (t < 0) t += 360.0;
  return t < 90.0 ? t + 360.0 : t;
}

}  // namespace

const std::vector<std::string>& calibration_readings() {
  static const std::vector<std::string> r = {"theta_B", "charge_peak", "shell_peak", "sensor_peak", "power"};
  return r;
}

const char* reading_unit(const std::string& r) { return r == "power" ? "kW" : "deg"; }

Reading read_reading(const JsonField& s, const std::string& r) {
  Reading out;
  if (r == "theta_B") {
    // Standard error of a median from the IQR: 1.2533 sigma / sqrt(n) with sigma = IQR / 1.349.
    const double n = num(s, "flights_landing"), iqr = num(s, "theta_B_iqr_deg");
    out.value = unwrap(num(s, "theta_B_median_deg"));
    out.se = n > 0 ? 0.929 * iqr / std::sqrt(n) : NAN;
  } else if (r == "charge_peak") {
    out.value = unwrap(num(s, "theta_peak_charge_deg"));
    out.se = num(s, "theta_peak_charge_se_deg");
  } else if (r == "shell_peak") {
    out.value = unwrap(num(s, "theta_peak_shell_deg"));
    out.se = num(s, "theta_peak_shell_se_deg");
  } else if (r == "sensor_peak") {
    out.value = unwrap(num(s, "theta_peak_sensor_deg"));
    out.se = num(s, "theta_peak_sensor_se_deg");
  } else if (r == "power") {
    const double kw = num(s, "power_kW_full_mill"), wpm = num(s, "power_W_per_m"), se = num(s, "power_W_per_m_stderr");
    out.value = kw;
    out.se = wpm != 0 ? se * kw / wpm : NAN;
  }
  return out;
}

Reading read_reading(const nlohmann::json& s, const std::string& r) { return read_reading(JsonField(s, "summary.json"), r); }

LinearFit weighted_line_fit(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& se) {
  LinearFit f;
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || !(se[i] > 0) || !std::isfinite(se[i])) continue;
    const double w = 1 / (se[i] * se[i]);
    sw += w, sx += w * x[i], sy += w * y[i], sxx += w * x[i] * x[i], sxy += w * x[i] * y[i], ++f.n;
  }
  const double d = sw * sxx - sx * sx;
  if (f.n < 2 || !(d > 0)) return f;
  f.ok = true;
  f.b = (sw * sxy - sx * sy) / d;
  f.a = (sy - f.b * sx) / sw;
  f.var_a = sxx / d, f.var_b = sw / d, f.cov_ab = -sx / d;
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || !(se[i] > 0) || !std::isfinite(se[i])) continue;
    const double r = (y[i] - f.a - f.b * x[i]) / se[i];
    f.chi2 += r * r;
  }
  if (f.n > 2) f.scale = std::max(1.0, f.chi2 / (f.n - 2));
  f.var_a *= f.scale, f.var_b *= f.scale, f.cov_ab *= f.scale;
  return f;
}

nlohmann::json to_json(const LinearFit& f) {
  return {{"ok", f.ok}, {"n", f.n}, {"a", f.a}, {"b", f.b}, {"var_a", f.var_a}, {"var_b", f.var_b}, {"cov_ab", f.cov_ab}, {"chi2", f.chi2}, {"scale", f.scale}};
}

LinearFit line_fit_from_json(const JsonField& j) {
  LinearFit f;
  f.ok = j.at("ok").boolean();
  f.n = int(j.at("n").integer(0, 1000000));
  for (auto [k, v] : {std::pair{"a", &f.a}, {"b", &f.b}, {"var_a", &f.var_a}, {"var_b", &f.var_b}, {"cov_ab", &f.cov_ab}, {"chi2", &f.chi2},
                      {"scale", &f.scale}})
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
