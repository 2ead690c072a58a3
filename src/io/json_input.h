// Typed reading of the JSON files millsim reads back (calibration.json, summary.json, millsim_case.json,
// frame headers): every failure is an InputError naming the file and the field, never an escaping
// nlohmann::json exception. Fields are named by their dotted path ("readings.theta_B.fit.var_b").
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace millsim {

/// Parses a JSON file read by the reader rule (io/input_file.h: a regular file, not NAME.tmp.<pid>, at most
/// kMaxJsonFileBytes). Throws InputError "path: ..." (the rule) or "path: not valid JSON (...)", with
/// `allowed` ("the --out directory of millsim calibrate") as the allowed input.
nlohmann::json read_json_file(const std::string& path, const std::string& allowed);

/// A field of a JSON document, for messages "file: key: what is wrong; allowed: ...".
class JsonField {
 public:
  JsonField(const nlohmann::json& j, std::string file, std::string key = "") : j_(&j), file_(std::move(file)), key_(std::move(key)) {}

  /// The member `name` of this object (refused when this is not an object or the member is missing).
  JsonField at(const std::string& name) const;
  bool has(const std::string& name) const { return j_->is_object() && j_->contains(name); }
  const nlohmann::json& json() const { return *j_; }
  const std::string& key() const { return key_; }

  double number() const;                                         ///< a number (integer or float; null is refused)
  double number_or_nan() const;                                  ///< a number, or NaN for null (how millsim writes NaN)
  std::int64_t integer(std::int64_t lo, std::int64_t hi) const;  ///< an integer in [lo, hi]
  std::uint64_t count(std::uint64_t hi) const;                   ///< a non-negative integer <= hi
  bool boolean() const;
  std::string string() const;
  const nlohmann::json& array() const;
  const nlohmann::json& object() const;

  [[noreturn]] void fail(const std::string& what, const std::string& allowed) const;

 private:
  [[noreturn]] void type_error(const char* expected) const;
  const nlohmann::json* j_;
  std::string file_, key_;
};

}  // namespace millsim
