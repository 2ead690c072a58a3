// Number formatting for reports and summaries: one printf-style number as text, and a number as JSON with
// NaN and infinities written as null (JSON has no NaN).
#pragma once

#include <cmath>
#include <cstdio>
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

/// The number as JSON, or null when it is NaN or infinite.
inline nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace millsim
