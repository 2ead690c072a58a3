#include "util/plot.h"

#include <sys/statvfs.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <utility>

#include "util/error.h"
#include "util/output.h"
#include "util/process_launcher.h"

namespace fs = std::filesystem;

namespace millsim {

namespace {

/// Whether `path` is a whole PNG: its signature first and its IEND chunk last. gnuplot can exit 0 with
/// a picture cut short when the disk fills (cairo's write error is not its exit status).
bool png_complete(const std::string& path) {
  static constexpr std::string_view kSignature("\x89PNG\r\n\x1a\n", 8), kEnd("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  std::ifstream f(path, std::ios::binary);
  char head[8] = {0}, tail[12] = {0};
  if (!f.read(head, 8) || std::string_view(head, 8) != kSignature) return false;
  f.seekg(-12, std::ios::end);
  return f.read(tail, 12) && std::string_view(tail, 12) == kEnd;
}

/// Why a picture in `dir` came out cut short, for the message: its filesystem's free space (a full disk
/// is the usual cause; gnuplot's own write error does not reach its exit status).
std::string cut_reason(const std::string& dir) {
  struct statvfs v {};
  if (::statvfs(dir.c_str(), &v) != 0) return "the picture is cut short";
  if (v.f_bavail == 0) return "the picture is cut short: No space left on device";
  return "the picture is cut short (" + std::to_string((unsigned long long)v.f_bavail * v.f_frsize / 1024) +
         " kB left on its filesystem: No space left on device for it?)";
}

}  // namespace

bool gnuplot_available() { return !find_on_path("gnuplot").empty(); }

std::string gnuplot_png_terminal(int w, int h) {
  // UTF-8 text: labels carry θ, α and ° as they are (the scripts millsim writes are UTF-8).
  return "set encoding utf8\nset terminal pngcairo size " + std::to_string(w) + "," + std::to_string(h) + " font 'Sans,11'\n";
}

namespace {

/// The smallest and largest finite value (lo > hi when there is none).
std::pair<double, double> finite_span(const std::vector<double>& v) {
  double lo = INFINITY, hi = -INFINITY;
  for (double x : v)
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  return {lo, hi};
}

}  // namespace

std::string gnuplot_theta_axis(const std::vector<double>& v, double pad) {
  auto [lo, hi] = finite_span(v);
  std::string out = "u(x) = (x < 90 ? x + 360 : x)\n";
  if (!(lo <= hi)) return out;
  lo -= pad, hi += pad;
  const double span = hi - lo;
  const int step = span <= 16 ? 2 : span <= 40 ? 5 : span <= 90 ? 10 : span <= 180 ? 20 : 30;
  out += "set yrange [" + std::to_string(lo) + ":" + std::to_string(hi) + "]\nset ytics (";
  bool first = true;
  for (long t = long(std::ceil(lo / step)) * step; t <= hi; t += step) {
    out += std::string(first ? "" : ", ") + "'" + std::to_string(((t % 360) + 360) % 360) + "' " + std::to_string(t);
    first = false;
  }
  return out + ")\n";
}

std::string gnuplot_x_range(const std::vector<double>& v, double pad) {
  const auto [lo, hi] = finite_span(v);
  if (!(lo <= hi)) return "";
  return "set xrange [" + std::to_string(lo - pad) + ":" + std::to_string(hi + pad) + "]\n";
}

void run_gnuplot(const std::string& dir, const std::string& png_name, const std::string& script) {
  if (!gnuplot_available()) throw ToolError("gnuplot not found: install the Debian package gnuplot-nox to make " + png_name);
  const std::string stem = fs::path(png_name).stem().string();
  const std::string tmp_png = temporary_name(png_name);  // fig.png.millsim.tmp.<pid>: unique to this process, swept if left
  // The kept script makes the figure by itself (`gnuplot fig.gp`); millsim points it at a temporary
  // name first so that a failed plot never leaves a figure that looks whole.
  write_file_atomic(join_path(dir, stem + ".gp"), "if (!exists(\"outfile\")) outfile = '" + png_name + "'\n" + script);
  const std::string log = stem + ".gp.log";
  // In the figure's folder, its messages into the log. gnuplot is a child of the launcher's process group: a
  // stop signal reaches it and it does not outlive this process (util/process_launcher.h).
  ProcessSpec gp;
  gp.argv = {"gnuplot", "-e", "outfile='" + tmp_png + "'", stem + ".gp"};
  gp.cwd = dir;
  gp.log_path = log;
  const int rc = launch_process(gp).exit_status;
  std::error_code ec;
  if (rc != 0 || !fs::exists(join_path(dir, tmp_png), ec)) {
    fs::remove(join_path(dir, tmp_png), ec);  // gnuplot may leave half a picture
    throw ToolError("gnuplot failed making " + join_path(dir, png_name) + " (see " + join_path(dir, log) + ")");
  }
  if (!png_complete(join_path(dir, tmp_png))) {
    fs::remove(join_path(dir, tmp_png), ec);
    if (fs::file_size(join_path(dir, log), ec) == 0) fs::remove(join_path(dir, log), ec);  // no message of gnuplot's to keep
    throw OutputError(join_path(dir, png_name) + ": gnuplot ended without error but " + cut_reason(dir));
  }
  fs::remove(join_path(dir, log), ec);
  fs::rename(join_path(dir, tmp_png), join_path(dir, png_name), ec);
  if (ec) {
    std::error_code ec2;
    fs::remove(join_path(dir, tmp_png), ec2);
    throw OutputError("cannot rename plot to " + png_name + ": " + ec.message());
  }
}

}  // namespace millsim
