// Measurements: what one run measured, published by the runner and its observers, written as summary.json
// and read back from it into the same type. Every name is one of the catalogue's (measurement_catalogue.h);
// a number carries its unit (from the catalogue), its standard error (NaN: none stated) and the number of
// samples it rests on (0: not stated).
//
// summary.json layout (summary_format 2): every entry's value at the top level under its name, as before
// (NaN written as null); and under "measurements" one object per numeric entry:
//   "theta_B_median_deg": {"unit": "deg", "se": 1.3, "samples": 57}
// with "se" and "samples" present only when stated. Readers of other tools may ignore "measurements".
// A summary of format 1 (no "measurements") is read with the errors derived from the fields beside the values.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "observe/measurement_catalogue.h"

namespace millsim {

struct Measurement {
  const MeasureSpec* spec = nullptr;
  std::array<double, 2> value{NAN, NAN};       ///< Number: value[0]; Pair: (y, z). Unit: spec->unit
  double se = NAN;                             ///< standard error of value[0] (NaN: none stated). Unit: spec->unit
  std::int64_t samples = 0;                    ///< samples the value rests on (0: not stated)
  std::int64_t count = 0;                      ///< Count
  std::string text;                            ///< Text
  bool flag = false;                           ///< Flag
  std::map<std::string, std::int64_t> counts;  ///< Counts
};

class Measurements {
 public:
  // Publishing. A name outside the catalogue, or of another kind, is a programming error (std::logic_error).
  void put_number(const std::string& name, double value, double se = NAN, std::int64_t samples = 0);
  void put_pair(const std::string& name, double y, double z);
  void put_count(const std::string& name, std::int64_t v);
  void put_text(const std::string& name, const std::string& v);
  void put_flag(const std::string& name, bool v);
  void put_counts(const std::string& name, const std::map<std::string, std::int64_t>& v);

  // Reading. Absent entries read as NaN, 0, "", false or the fallback given; the name must be in the catalogue.
  bool has(const std::string& name) const;
  /// A Number, or a Count as a double; NaN when absent or null.
  double number(const std::string& name) const;
  /// The standard error of a Number (NaN when none was stated).
  double se(const std::string& name) const;
  /// The samples a Number rests on (0 when not stated).
  std::int64_t samples(const std::string& name) const;
  /// Component i (0: y, 1: z) of a Pair; NaN when absent.
  double pair(const std::string& name, int i) const;
  std::int64_t count(const std::string& name, std::int64_t fallback = 0) const;
  std::string text(const std::string& name, const std::string& fallback = "") const;
  bool flag(const std::string& name, bool fallback = false) const;
  std::map<std::string, std::int64_t> counts(const std::string& name) const;

  /// The entries in publishing order.
  const std::vector<Measurement>& entries() const { return entries_; }

  /// summary.json (layout above).
  nlohmann::json to_json() const;
  /// Reads a summary.json document; `file` names it in messages. A catalogued entry of the wrong type is an
  /// InputError "file: key: wrong type ..."; names outside the catalogue are ignored (a newer millsim's).
  static Measurements from_json(const nlohmann::json& j, const std::string& file);

 private:
  /// A summary of format 1 had no "measurements" section: the errors come from the fields beside the values.
  void derive_legacy_errors();
  /// The entry of `spec`, or nullptr when it was not published.
  const Measurement* entry(const MeasureSpec& spec) const;
  Measurement* entry(const MeasureSpec& spec) { return const_cast<Measurement*>(std::as_const(*this).entry(spec)); }
  /// A fresh entry of `spec` (replacing one published before).
  Measurement& slot(const MeasureSpec& spec);
  /// The entry `name` read as `kind` (a Count reads as a Number too), or nullptr.
  const Measurement* find(const std::string& name, MeasureKind kind) const;
  std::vector<Measurement> entries_;
};

/// Reads DIR's summary.json as millsim run wrote it (InputError naming the file when it cannot be read,
/// is not JSON, or holds an entry of the wrong type).
Measurements read_summary(const std::string& path);

}  // namespace millsim
