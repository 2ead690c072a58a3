#include "io/json_input.h"

#include <cmath>
#include <limits>

#include "io/input_file.h"
#include "util/error.h"

namespace millsim {
namespace {

const char* type_name(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::object:
      return "an object";
    case nlohmann::json::value_t::array:
      return "a list";
    case nlohmann::json::value_t::string:
      return "a string";
    case nlohmann::json::value_t::boolean:
      return "a boolean";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
      return "an integer";
    case nlohmann::json::value_t::number_float:
      return "a number";
    default:
      return "binary data";
  }
}

}  // namespace

nlohmann::json read_json_file(const std::string& path, const std::string& allowed) {
  const std::string text = read_input_file(path, kMaxJsonFileBytes, allowed);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not valid JSON (" + std::string(e.what()) + "); allowed: " + allowed);
  }
}

void JsonField::fail(const std::string& what, const std::string& allowed) const {
  throw InputError(file_ + ": " + (key_.empty() ? std::string("(top level)") : key_) + ": " + what + "; allowed: " + allowed);
}

void JsonField::type_error(const char* expected) const { fail(std::string("wrong type: got ") + type_name(*j_), expected); }

JsonField JsonField::at(const std::string& name) const {
  const std::string k = key_.empty() ? name : key_ + "." + name;
  if (!j_->is_object()) type_error("an object");
  auto it = j_->find(name);
  if (it == j_->end()) throw InputError(file_ + ": " + k + ": missing; allowed: the file as millsim writes it");
  return JsonField(*it, file_, k);
}

double JsonField::number() const {
  if (!j_->is_number()) type_error("a number");
  return j_->get<double>();
}

double JsonField::number_or_nan() const {
  if (j_->is_null()) return std::numeric_limits<double>::quiet_NaN();
  return number();
}

std::int64_t JsonField::integer(std::int64_t lo, std::int64_t hi) const {
  if (j_->is_number_unsigned()) {
    const auto u = j_->get<std::uint64_t>();
    if (u > std::uint64_t(std::numeric_limits<std::int64_t>::max()) || std::int64_t(u) > hi)
      fail(std::to_string(u) + " is out of range", std::to_string(lo) + " to " + std::to_string(hi));
    return std::int64_t(u);
  }
  if (!j_->is_number_integer()) type_error("an integer");
  const auto v = j_->get<std::int64_t>();
  if (v < lo || v > hi) fail(std::to_string(v) + " is out of range", std::to_string(lo) + " to " + std::to_string(hi));
  return v;
}

std::uint64_t JsonField::count(std::uint64_t hi) const {
  if (!j_->is_number_unsigned() && !(j_->is_number_integer() && j_->get<std::int64_t>() >= 0)) {
    if (j_->is_number_integer()) fail(std::to_string(j_->get<std::int64_t>()) + " is negative", "0 to " + std::to_string(hi));
    type_error("a non-negative integer");
  }
  const auto v = j_->get<std::uint64_t>();
  if (v > hi) fail(std::to_string(v) + " is out of range", "0 to " + std::to_string(hi));
  return v;
}

bool JsonField::boolean() const {
  if (!j_->is_boolean()) type_error("true or false");
  return j_->get<bool>();
}

std::string JsonField::string() const {
  if (!j_->is_string()) type_error("a string");
  return j_->get<std::string>();
}

const nlohmann::json& JsonField::array() const {
  if (!j_->is_array()) type_error("a list");
  return *j_;
}

const nlohmann::json& JsonField::object() const {
  if (!j_->is_object()) type_error("an object");
  return *j_;
}

}  // namespace millsim
