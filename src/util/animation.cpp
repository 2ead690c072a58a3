#include "util/animation.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace millsim {
namespace {

bool have(const char* tool) { return std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) == 0; }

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
  std::string cmd;
  if (have("ffmpeg")) {
    // The concat demuxer takes the pictures in the given order whatever their names.
    const std::string list = out_path + ".frames.txt";
    std::ofstream l(list);
    for (const auto& p : pngs) l << "file " << quote(fs::absolute(p).string()) << "\nduration " << 1.0 / fps << "\n";
    l << "file " << quote(fs::absolute(pngs.back()).string()) << "\n";
    l.close();
    const std::string codec = ext == ".mp4" ? " -c:v libx264 -pix_fmt yuv420p -vf pad=ceil(iw/2)*2:ceil(ih/2)*2" : "";
    cmd = "ffmpeg -y -loglevel error -f concat -safe 0 -i " + quote(list) + codec + " " + quote(tmp);
    r.tool = "ffmpeg";
    const int rc = std::system(cmd.c_str());
    std::error_code ec;
    fs::remove(list, ec);
    if (rc != 0 || !fs::exists(tmp)) {
      r.note = "animation failed: ffmpeg returned " + std::to_string(rc);
      fs::remove(tmp, ec);
      return r;
    }
  } else if (ext == ".gif" && have("convert")) {
    cmd = "convert -delay " + std::to_string(int(100.0 / fps + 0.5)) + " -loop 0";
    for (const auto& p : pngs) cmd += " " + quote(p);
    cmd += " " + quote(tmp) + " >/dev/null 2>&1";
    r.tool = "convert";
    const int rc = std::system(cmd.c_str());
    std::error_code ec;
    if (rc != 0 || !fs::exists(tmp)) {
      r.note = "animation failed: convert returned " + std::to_string(rc);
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
