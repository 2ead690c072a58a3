#include "util/animation.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "util/error.h"
#include "util/process_launcher.h"

namespace fs = std::filesystem;

namespace millsim {
namespace {

bool have(const char* tool) { return !find_on_path(tool).empty(); }

/// Runs a tool (util/process_launcher.h) and returns its exit status (-1: killed by a signal, or it could not
/// start; `why` then says so).
int run_tool(const ProcessSpec& spec, std::string& why) {
  try {
    return launch_process(spec).exit_status;
  } catch (const RunError& e) {
    why = std::string(": ") + e.what();
    return -1;
  }
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

AnimationResult make_animation(const std::vector<std::string>& pngs, const std::string& out_path, double fps) {
  AnimationResult r;
  if (pngs.size() < 2) {
    r.note = "animation skipped: it needs at least 2 pictures (" + std::to_string(pngs.size()) + " given)";
    return r;
  }
  const std::string ext = fs::path(out_path).extension().string();
  const std::string tmp = out_path + ".tmp" + ext;
  if (have("ffmpeg")) {
    // The concat demuxer takes the pictures in the given order whatever their names.
    const std::string list = out_path + ".frames.txt";
    std::ofstream l(list);
    for (const auto& p : pngs) l << "file " << quote(fs::absolute(p).string()) << "\nduration " << 1.0 / fps << "\n";
    l << "file " << quote(fs::absolute(pngs.back()).string()) << "\n";
    l.close();
    ProcessSpec ff;
    ff.argv = {"ffmpeg", "-y", "-loglevel", "error", "-f", "concat", "-safe", "0", "-i", list};
    if (ext == ".mp4") ff.argv.insert(ff.argv.end(), {"-c:v", "libx264", "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"});
    ff.argv.push_back(tmp);
    r.tool = "ffmpeg";
    std::string why;
    const int rc = run_tool(ff, why);
    std::error_code ec;
    fs::remove(list, ec);
    if (rc != 0 || !fs::exists(tmp)) {
      r.note = "animation failed: ffmpeg returned " + std::to_string(rc) + why;
      fs::remove(tmp, ec);
      return r;
    }
  } else if (ext == ".gif" && have("convert")) {
    ProcessSpec cv;
    cv.argv = {"convert", "-delay", std::to_string(int(100.0 / fps + 0.5)), "-loop", "0"};
    cv.argv.insert(cv.argv.end(), pngs.begin(), pngs.end());
    cv.argv.push_back(tmp);
    cv.log_path = "/dev/null";
    r.tool = "convert";
    std::string why;
    const int rc = run_tool(cv, why);
    std::error_code ec;
    if (rc != 0 || !fs::exists(tmp)) {
      r.note = "animation failed: convert returned " + std::to_string(rc) + why;
      fs::remove(tmp, ec);
      return r;
    }
  } else {
    r.note = "animation skipped: no ffmpeg" + std::string(ext == ".gif" ? " or ImageMagick convert" : "") +
             " found (install the Debian package ffmpeg" + (ext == ".gif" ? " or imagemagick" : "") + ")";
    return r;
  }
  std::error_code ec;
  fs::rename(tmp, out_path, ec);
  if (ec) {
    r.note = "animation failed: cannot rename " + tmp + ": " + ec.message();
    return r;
  }
  r.written = true;
  return r;
}

}  // namespace millsim
