#include "run/run_files.h"

#include <algorithm>
#include <array>
#include <filesystem>
#include <regex>
#include <system_error>

#include "io/checkpoint_file.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim {
namespace fs = std::filesystem;

namespace {

// The tables and records a run writes at the top of its folder.
constexpr std::array<const char*, 17> kTopFiles = {
    "summary.json",      "manifest.json",          kCheckpointName,         "settled_bed.msf",         "psd.csv",
    "timeseries.csv",    "flights.csv",            "flights_outer_layer.csv", "ball_C.csv",
    "profile.csv",       "shell_impacts.csv",      "collision_spectrum.csv",  "shell_sensor.csv",
    "shell_sensor_map.csv", "shell_vibration.csv", "shell_vibration_map.csv", "shell_vibration_psd.csv"};
// The pictures a run draws with gnuplot; each has NAME.png, its script NAME.gp and gnuplot's log NAME.gp.log.
constexpr std::array<const char*, 4> kPictures = {"timeseries", "shell_impacts", "collision_spectrum", "shell_vibration"};

bool is_top_file(const std::string& name) {
  if (std::find(kTopFiles.begin(), kTopFiles.end(), name) != kTopFiles.end()) return true;
  for (const char* p : kPictures) {
    const std::string s = p;
    if (name == s + ".png" || name == s + ".gp" || name == s + ".gp.log") return true;
  }
  return false;
}

bool is_frames_file(const std::string& name) {
  static const std::regex frame(R"((frame|drum)_[0-9]{6}\.(msf|vtp))");
  return name == "frames.pvd" || std::regex_match(name, frame);
}

bool is_snapshot_file(const std::string& name) {
  static const std::regex png(R"(frame_[0-9]{6}\.png)");
  return std::regex_match(name, png);
}

// The subfolders a run writes, which a clear removes when it leaves them empty.
constexpr std::array<const char*, 2> kSubfolders = {"frames", "snapshots"};

}  // namespace

bool is_run_file(const std::string& relative) {
  const auto slash = relative.find('/');
  if (slash == std::string::npos) return is_top_file(relative);
  if (relative.find('/', slash + 1) != std::string::npos) return false;
  const std::string folder = relative.substr(0, slash), name = relative.substr(slash + 1);
  return (folder == "frames" && is_frames_file(name)) || (folder == "snapshots" && is_snapshot_file(name));
}

ClearedRun clear_earlier_run(const std::string& dir) {
  ClearedRun c;
  const auto remove_in = [&](const fs::path& folder, const std::string& prefix) {
    std::error_code ec;
    if (!prefix.empty() && fs::is_symlink(folder, ec)) return;  // a linked frames/ is the user's
    if (!fs::is_directory(folder, ec)) return;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string rel = prefix + it->path().filename().string();
      // Only regular files (a symlink is the user's, whatever its name).
      if (!it->is_regular_file(ec) || it->is_symlink(ec) || !is_run_file(rel)) continue;
      c.files.push_back(rel);
    }
    if (ec) throw OutputError(folder.string() + ": cannot list the folder to clear an earlier run's files: " + ec.message());
  };
  remove_in(dir, "");
  for (const char* sub : kSubfolders) remove_in(fs::path(dir) / sub, std::string(sub) + "/");
  std::sort(c.files.begin(), c.files.end());
  for (const std::string& rel : c.files) {
    std::error_code ec;
    fs::remove(fs::path(dir) / rel, ec);
    if (ec) throw OutputError(join_path(dir, rel) + ": cannot remove this file of an earlier run: " + ec.message());
    if (rel == kCheckpointName) c.had_checkpoint = true;
  }
  for (const char* sub : kSubfolders) {
    std::error_code ec;
    const fs::path folder = fs::path(dir) / sub;
    if (!fs::is_symlink(folder, ec) && fs::is_directory(folder, ec) && fs::is_empty(folder, ec)) fs::remove(folder, ec);
  }
  return c;
}

std::string cleared_run_line(const std::string& dir, const ClearedRun& c) {
  if (c.files.empty()) return "";
  std::string line = dir + ": cleared " + std::to_string(c.files.size()) + " file" + (c.files.size() == 1 ? "" : "s") +
                     " of an earlier run (millsim run's own names; other files kept)";
  if (c.had_checkpoint) line += "; its checkpoint.msc among them (millsim run --resume DIR continues a run instead)";
  return line;
}

}  // namespace millsim
