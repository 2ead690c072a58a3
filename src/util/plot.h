// Plots through gnuplot (Debian package gnuplot-nox): millsim writes a script beside the figure and runs it.
#pragma once

#include <string>
#include <vector>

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

/// gnuplot lines for a y axis of shell angles read from tables that print them wrapped to [0, 360)
/// (util/format.h theta_text): defines u(x), which takes such an angle to the branch [90, 450)
/// (scene/shell_angle.h, so a curve across the bottom point C stays in one piece), sets the y range to the
/// span of `branch_values_deg` (on that branch; NaN ignored) padded by `pad_deg`, and labels the ticks as the
/// tables print them (370 reads 10). Plot a column as (u(column('theta_B_median_deg'))).
std::string gnuplot_theta_axis(const std::vector<double>& branch_values_deg, double pad_deg = 4);

/// gnuplot lines for an x range that ends at the data: [lo - pad, hi + pad] of the finite `values` (autoscale
/// would run on to the next tick, 18 % for fills up to 15 %).
std::string gnuplot_x_range(const std::vector<double>& values, double pad);

}  // namespace millsim
