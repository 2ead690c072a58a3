#include "run/shared_bed.h"

#include <chrono>
#include <filesystem>
#include <sstream>
#include <toml++/toml.h>

#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"
#include "util/hash.h"
#include "util/output.h"

namespace millsim {

Scene bed_scene(const Scene& scene) {
  toml::table t = toml::parse(scene.resolved_toml, scene.source_path);  // millsim's own resolved text
  t.erase("engine");
  t.erase("outputs");
  t.erase("title");
  if (toml::table* run = t["run"].as_table()) {
    run->erase("bed");
    run->insert_or_assign("duration_s", 0.0);
    run->insert_or_assign("startup_s", 0.0);
    run->insert_or_assign("spinup_s", 0.0);
  }
  t.insert_or_assign("engine", toml::table{{"kind", "dem"}});
  t.insert_or_assign("outputs", toml::table{{"settled_bed", true}});
  std::ostringstream o;
  o << t;
  Scene s = load_scene_text(o.str(), "settled_bed");
  s.source_path = scene.source_path;
  return s;
}

std::string shared_bed_key(const Scene& scene) {
  const Scene b = bed_scene(scene);
  Fnv1a h;
  h.add(b.resolved_toml.data(), b.resolved_toml.size());
  return h.hex();
}

SharedBed shared_bed(const Scene& scene, const std::string& beds_dir) {
  const Scene b = bed_scene(scene);
  const std::string dir = join_path(beds_dir, shared_bed_key(scene));
  SharedBed out;
  out.path = std::filesystem::absolute(join_path(dir, "settled_bed.msf")).string();
  if (std::filesystem::exists(out.path)) return out;
  RunOptions o;
  o.out_dir = dir;
  o.command_line = "shared bed of " + scene.source_path;
  const auto t0 = std::chrono::steady_clock::now();
  const RunOutcome r = run_scene(b, o);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (r.interrupted) throw RunError("settling the shared bed " + dir + ": interrupted");
  if (r.failed || !std::filesystem::exists(out.path)) throw RunError("settling the shared bed " + dir + " failed: " + r.failure);
  out.made = true;
  return out;
}

}  // namespace millsim
