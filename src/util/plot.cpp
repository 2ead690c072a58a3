#include "util/plot.h"

#include <filesystem>

#include "util/error.h"
#include "util/output.h"
#include "util/process_launcher.h"

namespace fs = std::filesystem;

namespace millsim {

bool gnuplot_available() { return !find_on_path("gnuplot").empty(); }

std::string gnuplot_png_terminal(int w, int h) {
  // UTF-8 text: labels carry θ, α and ° as they are (the scripts millsim writes are UTF-8).
  return "set encoding utf8\nset terminal pngcairo size " + std::to_string(w) + "," + std::to_string(h) + " font 'Sans,11'\n";
}

void run_gnuplot(const std::string& dir, const std::string& png_name, const std::string& script) {
  if (!gnuplot_available()) throw RunError("gnuplot not found: install the Debian package gnuplot-nox to make " + png_name);
  const std::string stem = fs::path(png_name).stem().string();
  const std::string tmp_png = temporary_name(png_name);  // fig.png.tmp.<pid>: unique to this process, swept if left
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
    throw RunError("gnuplot failed making " + join_path(dir, png_name) + " (see " + join_path(dir, log) + ")");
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
