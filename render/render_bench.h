// RenderBench: `millsim render --bench`, the renderer timed on a synthetic frame of N spheres in the paper's
// mill (R = 1.75 m, 72 staves, 24 lifter bars, a 0.25 m slice): the context and shaders, a first (untimed
// shader JIT) draw, 5 timed draws and 5 timed PNG writes, printed as a table on stdout.
#pragma once

#include <string>

#include "render/render_options.h"

namespace millsim::render {

/// Runs the bench with `spheres` spheres in a width x height px picture coloured as `base` says (with a
/// caption when `caption`), and prints its table. The picture is kept as out_dir/bench_N.png when out_dir is
/// given, otherwise written to a temporary file that is removed. Throws InputError for a sphere count
/// outside 1-10000000.
void run_render_bench(int spheres, int width_px, int height_px, const RenderOptions& base, bool caption, const std::string& out_dir);

}  // namespace millsim::render
