#include "util/animation.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "util/error.h"
#include "util/process_launcher.h"

namespace fs = std::filesystem;

namespace millsim {
namespace {

bool have(const char* tool) { return !find_on_path(tool).empty(); }

/// Runs a tool (util/process_launcher.h) with its stdout and stderr in `log`; "" when it exited 0, else how
/// it ended and what it said ("ffmpeg exited with status 1: <its messages>").
std::string run_tool(ProcessSpec spec, const std::string& log) {
  spec.log_path = log;
  const std::string tool = spec.argv.empty() ? std::string("the tool") : spec.argv[0];
  std::string ended;
  try {
    const ProcessResult p = launch_process(spec);
    if (p.exit_status == 0) return "";
    ended = p.term_signal ? tool + " was killed by signal " + std::to_string(p.term_signal) : tool + " exited with status " + std::to_string(p.exit_status);
  } catch (const RunError& e) {
    return tool + " could not start: " + e.what();
  }
  const std::string said = log_tail(log, 600, true);
  return ended + (said.empty() ? ", saying nothing" : ": " + said);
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
  const std::string log = out_path + ".log.millsim.tmp." + std::to_string(::getpid());  // the tool's messages, for the note
  // The tool's command: ffmpeg for either format, ImageMagick's convert for a GIF without it.
  ProcessSpec spec;
  std::string list;  // ffmpeg's list of the pictures, removed after it
  if (have("ffmpeg")) {
    // The concat demuxer takes the pictures in the given order whatever their names.
    list = out_path + ".frames.txt";
    std::ofstream l(list);
    for (const auto& p : pngs) l << "file " << quote(fs::absolute(p).string()) << "\nduration " << 1.0 / fps << "\n";
    l << "file " << quote(fs::absolute(pngs.back()).string()) << "\n";
    l.close();
    spec.argv = {"ffmpeg", "-y", "-loglevel", "error", "-f", "concat", "-safe", "0", "-i", list};
    if (ext == ".mp4") spec.argv.insert(spec.argv.end(), {"-c:v", "libx264", "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"});
    r.tool = "ffmpeg";
  } else if (ext == ".gif" && have("convert")) {
    spec.argv = {"convert", "-delay", std::to_string(int(100.0 / fps + 0.5)), "-loop", "0"};
    spec.argv.insert(spec.argv.end(), pngs.begin(), pngs.end());
    r.tool = "convert";
  } else {
    r.note = "animation skipped: no ffmpeg" + std::string(ext == ".gif" ? " or ImageMagick convert" : "") +
             " found (install the Debian package ffmpeg" + (ext == ".gif" ? " or imagemagick" : "") + ")";
    return r;
  }
  spec.argv.push_back(tmp);
  const std::string why = run_tool(spec, log);
  {
    std::error_code ec;
    if (!list.empty()) fs::remove(list, ec);
    fs::remove(log, ec);
    if (!why.empty() || !fs::exists(tmp)) {
      r.note = why.empty() ? r.tool + " exited 0 but wrote no " + tmp : why;
      fs::remove(tmp, ec);
      return r;
    }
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
