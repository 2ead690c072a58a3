#include "observe/measurements.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "io/json_input.h"
#include "util/format.h"
#include "util/stats.h"

namespace millsim {
namespace {

constexpr int kSummaryFormat = 2;

/// The catalogue's entry `name`; a name outside it is a programming error.
const MeasureSpec& catalogued(const std::string& name) {
  const MeasureSpec* s = find_measurement(name);
  if (!s) throw std::logic_error("measurement '" + name + "' is not in the catalogue (observe/measurement_catalogue.cpp)");
  return *s;
}

/// The entry `name`, which must be of `kind` (or, where a Count may read as a Number, a Count).
const MeasureSpec& of_kind(const std::string& name, MeasureKind kind, bool count_as_number) {
  const MeasureSpec& s = catalogued(name);
  if (s.kind != kind && !(count_as_number && kind == MeasureKind::Number && s.kind == MeasureKind::Count))
    throw std::logic_error("measurement '" + name + "' is a " + kind_name(s.kind) + ", used as a " + kind_name(kind));
  return s;
}

}  // namespace

const Measurement* Measurements::entry(const MeasureSpec& spec) const {
  for (const auto& e : entries_)
    if (e.spec == &spec) return &e;
  return nullptr;
}

Measurement& Measurements::slot(const MeasureSpec& spec) {
  Measurement fresh;  // every field at its default
  fresh.spec = &spec;
  if (Measurement* e = entry(spec)) return *e = fresh;
  entries_.push_back(std::move(fresh));
  return entries_.back();
}

const Measurement* Measurements::find(const std::string& name, MeasureKind kind) const { return entry(of_kind(name, kind, true)); }

void Measurements::put_number(const std::string& name, double value, double se, std::int64_t samples) {
  Measurement& m = slot(of_kind(name, MeasureKind::Number, false));
  m.value[0] = value, m.se = se, m.samples = samples;
}
void Measurements::put_pair(const std::string& name, double y, double z) { slot(of_kind(name, MeasureKind::Pair, false)).value = {y, z}; }
void Measurements::put_count(const std::string& name, std::int64_t v) { slot(of_kind(name, MeasureKind::Count, false)).count = v; }
void Measurements::put_text(const std::string& name, const std::string& v) { slot(of_kind(name, MeasureKind::Text, false)).text = v; }
void Measurements::put_flag(const std::string& name, bool v) { slot(of_kind(name, MeasureKind::Flag, false)).flag = v; }
void Measurements::put_counts(const std::string& name, const std::map<std::string, std::int64_t>& v) {
  slot(of_kind(name, MeasureKind::Counts, false)).counts = v;
}

bool Measurements::has(const std::string& name) const { return entry(catalogued(name)) != nullptr; }

double Measurements::number(const std::string& name) const {
  const Measurement* m = find(name, MeasureKind::Number);
  if (!m) return NAN;
  return m->spec->kind == MeasureKind::Count ? double(m->count) : m->value[0];
}
double Measurements::se(const std::string& name) const {
  const Measurement* m = find(name, MeasureKind::Number);
  return m ? m->se : NAN;
}
std::int64_t Measurements::samples(const std::string& name) const {
  const Measurement* m = find(name, MeasureKind::Number);
  return m ? m->samples : 0;
}
double Measurements::pair(const std::string& name, int i) const {
  const Measurement* m = find(name, MeasureKind::Pair);
  return m && (i == 0 || i == 1) ? m->value[size_t(i)] : NAN;
}
std::int64_t Measurements::count(const std::string& name, std::int64_t fallback) const {
  const Measurement* m = find(name, MeasureKind::Count);
  return m ? m->count : fallback;
}
std::string Measurements::text(const std::string& name, const std::string& fallback) const {
  const Measurement* m = find(name, MeasureKind::Text);
  return m ? m->text : fallback;
}
bool Measurements::flag(const std::string& name, bool fallback) const {
  const Measurement* m = find(name, MeasureKind::Flag);
  return m ? m->flag : fallback;
}
std::map<std::string, std::int64_t> Measurements::counts(const std::string& name) const {
  const Measurement* m = find(name, MeasureKind::Counts);
  return m ? m->counts : std::map<std::string, std::int64_t>{};
}

nlohmann::json Measurements::to_json() const {
  nlohmann::json j, meta = nlohmann::json::object();
  j["summary_format"] = kSummaryFormat;
  for (const auto& e : entries_) {
    const char* n = e.spec->name;
    switch (e.spec->kind) {
      case MeasureKind::Number:
        j[n] = json_number(e.value[0]);
        break;
      case MeasureKind::Pair:
        j[n] = {json_number(e.value[0]), json_number(e.value[1])};
        break;
      case MeasureKind::Count:
        j[n] = e.count;
        break;
      case MeasureKind::Text:
        j[n] = e.text;
        break;
      case MeasureKind::Flag:
        j[n] = e.flag;
        break;
      case MeasureKind::Counts:
        j[n] = e.counts;
        break;
    }
    if (e.spec->kind == MeasureKind::Number || e.spec->kind == MeasureKind::Pair || e.spec->kind == MeasureKind::Count) {
      nlohmann::json m = {{"unit", e.spec->unit}};
      if (std::isfinite(e.se)) m["se"] = e.se;
      if (e.samples > 0) m["samples"] = e.samples;
      meta[n] = m;
    }
  }
  j["measurements"] = meta;
  return j;
}

Measurements Measurements::from_json(const nlohmann::json& j, const std::string& file) {
  const JsonField root(j, file);
  root.object();
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  Measurements out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const MeasureSpec* s = find_measurement(it.key());
    if (!s) continue;
    const JsonField f = root.at(it.key());
    if (it.key() == "summary_format") {  // written by to_json itself, not an entry
      f.integer(1, 1000);
      continue;
    }
    Measurement& m = out.slot(*s);
    switch (s->kind) {
      case MeasureKind::Number:
        m.value[0] = f.number_or_nan();
        break;
      case MeasureKind::Pair: {
        const auto& a = f.array();
        if (a.size() != 2) f.fail("a list of " + std::to_string(a.size()) + " numbers", "a list of two numbers (y, z)");
        for (size_t i = 0; i < 2; ++i) m.value[i] = JsonField(a[i], file, it.key() + "[" + std::to_string(i) + "]").number_or_nan();
        break;
      }
      case MeasureKind::Count:
        m.count = f.integer(-kMax, kMax);
        break;
      case MeasureKind::Text:
        m.text = f.string();
        break;
      case MeasureKind::Flag:
        m.flag = f.boolean();
        break;
      case MeasureKind::Counts:
        for (auto c = f.object().begin(); c != f.object().end(); ++c) m.counts[c.key()] = f.at(c.key()).integer(0, kMax);
        break;
    }
  }
  if (!root.has("measurements")) {
    out.derive_legacy_errors();
    return out;
  }
  const JsonField meta = root.at("measurements");
  for (auto it = meta.object().begin(); it != meta.object().end(); ++it) {
    const MeasureSpec* s = find_measurement(it.key());
    Measurement* m = s && s->kind == MeasureKind::Number ? out.entry(*s) : nullptr;
    if (!m) continue;
    const JsonField e = meta.at(it.key());
    if (e.has("se")) m->se = e.at("se").number_or_nan();
    if (e.has("samples")) m->samples = e.at("samples").integer(0, kMax);
  }
  return out;
}

void Measurements::derive_legacy_errors() {
  // summary_format 1 (before units and errors were published) kept the errors beside the values: the
  // medians' IQRs and sample counts, the power's block error, the peaks' own standard errors.
  const auto set = [&](const std::string& name, double se, std::int64_t n) {
    if (Measurement* m = entry(catalogued(name))) m->se = se, m->samples = n;
  };
  const std::int64_t all = count("flights"), landing = has("flights_landing") ? count("flights_landing") : all;
  if (has("theta_B_median_deg")) set("theta_B_median_deg", median_se(number("theta_B_iqr_deg"), double(landing)), landing);
  if (has("impact_speed_median_m_s")) set("impact_speed_median_m_s", median_se(number("impact_speed_iqr_m_s"), double(landing)), landing);
  if (has("detach_theta_median_deg")) set("detach_theta_median_deg", median_se(number("detach_theta_iqr_deg"), double(all)), all);
  const double wpm = number("power_W_per_m"), wpm_se = number("power_W_per_m_stderr");
  const std::int64_t blocks = count("power_blocks");
  if (has("power_W_per_m")) set("power_W_per_m", wpm_se, blocks);
  if (has("power_kW_full_mill")) set("power_kW_full_mill", wpm != 0 ? wpm_se * number("power_kW_full_mill") / wpm : NAN, blocks);
  const std::int64_t peak_blocks = count("theta_peak_blocks");
  for (const char* p : {"shell", "charge", "sensor"}) {
    const std::string v = std::string("theta_peak_") + p + "_deg", e = std::string("theta_peak_") + p + "_se_deg";
    if (has(v)) set(v, number(e), std::string(p) == "sensor" ? 0 : peak_blocks);
  }
}

Measurements read_summary(const std::string& path) {
  return Measurements::from_json(read_json_file(path, "a summary.json written by millsim run"), path);
}

}  // namespace millsim
