#include "run/kept_run.h"

#include <filesystem>
#include <sstream>
#include <toml++/toml.h>

#include "io/input_file.h"
#include "io/json_input.h"
#include "run/shared_bed.h"
#include "util/error.h"
#include "util/output.h"

namespace fs = std::filesystem;

namespace millsim {
namespace {

/// Whether `bed` (a run.bed value) names the shared bed `key` wherever its folder lies: .../KEY/settled_bed.msf.
bool names_shared_bed(const std::string& bed, const std::string& key) {
  const fs::path p(bed);
  return p.filename() == "settled_bed.msf" && p.parent_path().filename() == key;
}

/// `text` parsed, its run.bed removed, printed again ("" when it is no TOML).
std::string without_bed(const std::string& text) {
  try {
    toml::table t = toml::parse(text);
    if (toml::table* run = t["run"].as_table()) run->erase("bed");
    std::ostringstream o;
    o << t;
    return o.str();
  } catch (const toml::parse_error&) {
    return "";
  }
}

/// The run.bed value of a resolved scene text ("" when none or no TOML).
std::string bed_of(const std::string& text) {
  try {
    return toml::parse(text)["run"]["bed"].value_or(std::string());
  } catch (const toml::parse_error&) {
    return "";
  }
}

/// The summary of a finished run of `scene` in `dir`, or an InputError saying what is wrong.
Measurements finished_summary(const std::string& dir, const Scene& scene) {
  const std::string mp = join_path(dir, "manifest.json"), sp = join_path(dir, "summary.json");
  // The reader rule (io/input_file.h) before anything is parsed: a directory or FIFO in a file's place is damage.
  check_input_file(sp, kMaxJsonFileBytes, "the summary.json of a run of millsim");
  check_input_file(mp, kMaxJsonFileBytes, "the manifest.json of a run of millsim");
  const nlohmann::json manifest = read_json_file(mp, "a manifest.json written by millsim run");
  const JsonField scene_text = JsonField(manifest, mp).at("resolved_scene_toml");
  if (!same_sweep_scene(scene_text.string(), scene)) throw InputError("it holds another scene");
  Measurements m = read_summary(sp);  // every catalogued entry of the right type, or an InputError naming it
  if (!m.has("partial")) throw InputError(sp + ": partial: missing (a finished run's says false)");
  if (m.flag("partial")) throw InputError("it stopped before its end (partial)");
  if (m.flag("failed")) throw InputError("it was stopped by a health check");
  if (m.flag("interrupted")) throw InputError("it was interrupted");
  return m;
}

}  // namespace

bool same_sweep_scene(const std::string& stored_toml, const Scene& scene) {
  if (stored_toml == scene.resolved_toml) return true;
  const std::string bed = scene.run.bed, stored_bed = bed_of(stored_toml);
  if (bed.empty() || stored_bed.empty() || !(scene.run.settle_s > 0)) return false;
  std::string key;
  try {
    key = shared_bed_key(scene);
  } catch (const InputError&) {
    return false;
  }
  if (!names_shared_bed(bed, key) || !names_shared_bed(stored_bed, key)) return false;
  const std::string a = without_bed(stored_toml);
  return !a.empty() && a == without_bed(scene.resolved_toml);
}

KeptRun check_kept_run(const std::string& dir, const Scene& scene, const KeptFilesCheck& files) {
  KeptRun out;
  try {
    Measurements m = finished_summary(dir, scene);
    if (files) files(dir, scene, m);
    out.summary = std::move(m);
  } catch (const InputError& e) {
    out.why = e.what();
  } catch (const std::exception& e) {  // a reader's own failure (a filesystem or stream error): damage all the same
    out.why = std::string("its files cannot be read: ") + e.what();
  }
  return out;
}

}  // namespace millsim
