// Number formatting for reports and summaries: one printf-style number as text, and a number as JSON with
// NaN and infinities written as null (JSON has no NaN).
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>

namespace millsim {

/// One number through a printf format (e.g. "%.3f"); `not_finite` stands for NaN and infinities
/// (nullptr: what printf itself writes, "nan" or "inf").
inline std::string format_number(const char* format, double v, const char* not_finite = nullptr) {
  if (not_finite && !std::isfinite(v)) return not_finite;
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

/// A number at `digits` significant digits for people to read (console lines): fixed notation from 0.001
/// to 99999 ("877", "2.50", "0.00123", "12345": whole numbers keep their digits), otherwise a short
/// exponent ("4.60e6", "1.10e-5"); 0 as "0", NaN and infinities as "nan", "inf", "-inf".
inline std::string format_significant(double v, int digits = 3) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == 0) return "0";
  digits = digits < 1 ? 1 : (digits > 17 ? 17 : digits);
  char b[64];
  // The exponent after rounding to `digits` (9.996 at 3 digits is 1.00e1).
  std::snprintf(b, sizeof b, "%.*e", digits - 1, v);
  const char* e = std::strchr(b, 'e');
  const int exp10 = std::atoi(e + 1);
  if (exp10 >= -3 && exp10 < 5) {
    std::snprintf(b, sizeof b, "%.*f", digits - 1 - exp10 > 0 ? digits - 1 - exp10 : 0, v);
    return b;
  }
  return std::string(b, size_t(e - b)) + "e" + std::to_string(exp10);
}

/// A wrapped angle (shell angle theta, 0-360 deg) rounded to `decimals` places and wrapped after the
/// rounding, so that printing it with "%.<decimals>f" never gives 360 (359.996 at 2 places is 0). deg
inline double wrap_rounded_deg(double deg, int decimals) {
  if (!std::isfinite(deg)) return deg;
  const double scale = std::pow(10.0, decimals);
  double r = std::fmod(std::round(deg * scale) / scale, 360.0);
  if (r < 0) r += 360.0;
  if (r >= 360.0 - 0.5 / scale) r = 0.0;
  return r + 0.0;  // no negative zero
}

/// A shell angle as every report, table and figure label prints it: wrapped to [0, 360) after rounding to
/// `decimals` places (361.4 and 1.4 both print "1.4": 1.4 deg past the bottom point C in the direction of
/// rotation); `not_finite` for NaN. The analyses that fit or compare angles keep them on one continuous branch
/// inside (scene/shell_angle.h); only the printing is wrapped. deg
inline std::string theta_text(double deg, int decimals = 1, const char* not_finite = "nan") {
  if (!std::isfinite(deg)) return not_finite;
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, wrap_rounded_deg(deg, decimals));
  return b;
}

/// The number as JSON, or null when it is NaN or infinite.
inline nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace millsim
