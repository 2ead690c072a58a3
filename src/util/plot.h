// Plots through gnuplot (Debian package gnuplot-nox): millsim writes a script beside the figure and runs it.
#pragma once

#include <string>

namespace millsim {

/// True when a gnuplot executable is on PATH.
bool gnuplot_available();

/// Runs a gnuplot script in `dir`, producing `png_name` there. The script is kept as
/// <png_name without .png>.gp next to the figure (so a figure can be re-made or restyled by hand).
/// The script must write to the file named by the gnuplot variable `outfile`.
/// Throws ToolError (exit status 5) when gnuplot is missing or fails, OutputError when the picture it wrote is cut
/// short (a full disk).
void run_gnuplot(const std::string& dir, const std::string& png_name, const std::string& script);

/// Common terminal lines: UTF-8 text and pngcairo of the given size in px.
std::string gnuplot_png_terminal(int width_px = 900, int height_px = 600);

}  // namespace millsim
