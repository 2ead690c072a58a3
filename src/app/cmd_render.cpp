// millsim render FRAMEFILE... --out DIR [--width 1280] [--height 720] [--color species|speed] [--slab M]
//                [--no-caption] [--bench N]
// Renders stored particle frames (.msf) after the fact, with the look of a run's snapshots, to
// DIR/<frame name>.png (render/frame_pictures.h). --bench N times the renderer on a synthetic N-sphere
// frame in the paper's mill (render/render_bench.h).
#include <cmath>
#include <iostream>

#include "app/cli_util.h"
#include "app/commands.h"
#include "util/error.h"

#ifdef MILLSIM_HAVE_RENDER
#include "render/frame_pictures.h"
#include "render/render_bench.h"
#endif

namespace millsim::app {

int cmd_render(int argc, char** argv) {
#ifndef MILLSIM_HAVE_RENDER
  (void)argc;
  (void)argv;
  throw InputError(
      "millsim was built without the renderer: install libosmesa6-dev and libpng-dev (Debian) and reconfigure with "
      "-DMILLSIM_RENDER=ON");
#else
  cxxopts::Options opts(argv[0],
                        "Render stored particle frames (.msf, from outputs.frames_every_s) to DIR/<frame name>.png: the\n"
                        "cross-section seen along the mill axis (y to the right, z up), as the snapshots of a run.");
  opts.add_options()("frames", "frame files (.msf)", cxxopts::value<std::vector<std::string> >());
  add_out_option(opts);
  opts.add_options()("width", "picture width, px", cxxopts::value<int>()->default_value("1280"))("height", "picture height, px",
                                                                                                 cxxopts::value<int>()->default_value("720"))(
      "color", "particle colours: species (steel grey, coal black) or speed (colour scale to sqrt((omega R)^2 + 2 g R))",
      cxxopts::value<std::string>()->default_value("species"))("slab", "draw only particles with |x| < M/2, m (0 = all)",
                                                               cxxopts::value<double>()->default_value("0"))(
      "no-caption", "no caption line (scene title, fill level, engine, simulated time)")(
      "animation",
      "also make DIR/NAME (.gif or .mp4) from the pictures in the order given, with ffmpeg or ImageMagick "
      "when installed (skipped with a note otherwise)",
      cxxopts::value<std::string>())("fps", "pictures per second of the animation", cxxopts::value<double>()->default_value("10"))(
      "bench",
      "time the renderer on a synthetic frame of N spheres in the paper mill (5 draws, 5 PNG writes); "
      "--out, if given, keeps the picture",
      cxxopts::value<int>()->default_value("0"));
  opts.parse_positional({"frames"});
  opts.positional_help("FRAMEFILE...");
  cxxopts::ParseResult r;
  if (!parse_command(opts, argc, argv, r)) return 0;

  // Options, checked before anything is written.
  render::FramePictures job;
  job.width_px = r["width"].as<int>();
  job.height_px = r["height"].as<int>();
  for (auto [name, v] : {std::pair{"--width", job.width_px}, std::pair{"--height", job.height_px}})
    if (v < 16 || v > 16384) throw InputError(std::string(name) + ": " + std::to_string(v) + " px is not allowed; allowed: 16-16384");
  job.options.color = render::parse_color_mode(r["color"].as<std::string>(), "--color");
  job.options.slab_m = r["slab"].as<double>();
  if (!std::isfinite(job.options.slab_m) || job.options.slab_m < 0)
    throw InputError("--slab: " + std::to_string(job.options.slab_m) + " m is not allowed; allowed: 0 (all) or a thickness > 0 m");
  job.caption = !r.count("no-caption");
  // --bench keeps its picture only when --out is given.
  if (const int n = r["bench"].as<int>(); n != 0) {
    render::run_render_bench(n, job.width_px, job.height_px, job.options, job.caption, r.count("out") ? out_arg(r, "millsim render") : "");
    return 0;
  }
  if (!r.count("frames")) throw InputError("millsim render: no FRAMEFILE given; allowed: .msf files from a run's frames/ folder");
  job.out_dir = out_arg(r, "millsim render");
  job.animation = text_arg(r, "animation");
  job.fps = r["fps"].as<double>();
  job.files = r["frames"].as<std::vector<std::string> >();
  render::render_frame_pictures(job, std::cout);
  return 0;
#endif
}

}  // namespace millsim::app
