#include "run/shared_bed.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <toml++/toml.h>

#include "io/frame_file.h"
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

namespace {

bool finite(const std::vector<Eigen::Vector3d>& v) {
  return std::all_of(v.begin(), v.end(), [](const Eigen::Vector3d& x) { return x.allFinite(); });
}

}  // namespace

std::string shared_bed_damage(const std::string& path, const Scene& scene) {
  try {
    const StoredFrame f = read_frame_binary(path);  // the readers' rule (io/input_file.h) first: a directory or FIFO is damage
    if (f.scene_toml != bed_scene(scene).resolved_toml) return "settled from another scene";
    // A settled bed ends settling: t = 0 within a step (the frame of a turning charge is no bed to share).
    if (!(std::abs(f.frame.time_s) < 1e-2)) return "not at the end of settling (t = " + std::to_string(f.frame.time_s) + " s)";
    if (f.frame.size() == 0) return "no particles";
    if (!finite(f.frame.position_m) || !finite(f.frame.velocity_m_s) || !finite(f.frame.omega_rad_s)) return "a position, velocity or spin is not finite";
    return "";
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("unreadable: ") + e.what();
  }
}

SharedBed shared_bed(const Scene& scene, const std::string& beds_dir, bool fresh) {
  const Scene b = bed_scene(scene);
  const std::string dir = join_path(beds_dir, shared_bed_key(scene));
  SharedBed out;
  out.path = std::filesystem::absolute(join_path(dir, "settled_bed.msf")).string();
  std::error_code ec;
  const bool there = std::filesystem::exists(std::filesystem::symlink_status(out.path, ec));
  if (there) {
    out.why = fresh ? "--restart" : shared_bed_damage(out.path, scene);
    if (out.why.empty()) return out;
    if (!fresh) out.why = "the bed there was damaged: " + out.why;
  }
  std::filesystem::remove_all(dir, ec);  // no file of a damaged or earlier bed passes for the new one's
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
