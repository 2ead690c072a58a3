// millsim render FRAMEFILE... --out DIR [--width 1280] [--height 720] [--color species|speed] [--slab M]
//                [--no-caption] [--bench N]
// Renders stored particle frames (.msf) after the fact, with the look of a run's snapshots, to
// DIR/<frame name>.png. --bench N times the renderer on a synthetic N-sphere frame in the paper's mill.
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <string_view>

#include "app/cli_util.h"
#include "app/commands.h"
#include "engine/drum_geometry.h"
#include "io/frame_file.h"
#include "scene/scene_loader.h"
#include "util/animation.h"
#include "util/error.h"
#include "util/output.h"
#include "util/random.h"

#ifdef MILLSIM_HAVE_RENDER
#include "render/frame_renderer.h"
#include "render/image.h"
#include "render/render_options.h"
#endif

namespace fs = std::filesystem;

namespace millsim::app {

#ifdef MILLSIM_HAVE_RENDER
namespace {

using render::FrameRenderer;
using render::Image;
using render::RenderOptions;

/// The paper's mill as the bench draws it: R = 1.75 m, 72 staves, 24 lifter bars 0.06 m x 0.08 m, a 0.25 m
/// slice, coal of r = 0.01 m at 15 % fill (for the caption; the particles are bench_frame's).
Scene bench_scene(int n) {
  Scene s = default_scene();
  s.name = "render-bench";
  s.title = "render bench (" + std::to_string(n) + " synthetic spheres)";
  s.coal.present = true;
  s.coal.fill_fraction = 0.15;
  s.mill.liner.lifters = 24;
  s.mill.liner.lifter_height_m = 0.06;
  s.mill.liner.lifter_width_m = 0.08;
  s.run.slice_length_m = 0.25;
  return s;
}

/// A synthetic frame of n spheres below the 15 % bed surface (z < -0.65 m): 6 % balls of r = 0.02-0.03 m,
/// the rest coal of r = 0.01 m, at random places (they may overlap) with random speeds up to 4 m/s.
Frame bench_frame(const Scene& s, int n) {
  Rng rng(1);
  auto props = std::make_shared<ParticleProps>();
  Frame f;
  f.time_s = 1.0;
  f.drum_angle_rad = 0.3;
  const int balls = n * 6 / 100;
  const double R = s.mill.radius_m - s.mill.liner.lifter_height_m, half = 0.5 * s.run.slice_length_m;
  for (int i = 0; i < n; ++i) {
    const bool ball = i < balls;
    const double r = ball ? rng.uniform(0.02, 0.03) : 0.01;
    // Rejection sampling in the circular segment below the bed surface.
    Eigen::Vector3d x;
    do x = {rng.uniform(-half + r, half - r), rng.uniform(-R, R), rng.uniform(-R, -0.65)};
    while (std::hypot(x.y(), x.z()) > R - r);
    const double m = 4.0 / 3.0 * M_PI * r * r * r * (ball ? 7800.0 : 1300.0);
    props->radius_m.push_back(r);
    props->mass_kg.push_back(m);
    props->inertia_kg_m2.push_back(0.4 * m * r * r);
    props->species.push_back(ball ? Species::Ball : Species::Coal);
    f.position_m.push_back(x);
    f.velocity_m_s.push_back(Eigen::Vector3d(0, rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized() * rng.uniform(0, 4));
    f.omega_rad_s.push_back(Eigen::Vector3d::Zero());
    f.contacts.push_back(0);
  }
  props->balls = balls;
  f.props = props;
  return f;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// --bench: renders the synthetic frame 5 times (after one untimed warm-up) and writes it as PNG 5 times.
int run_bench(int n, int w, int h, const RenderOptions& base, bool caption, const std::string& out_dir) {
  if (n < 1 || n > 10'000'000) throw InputError("--bench: " + std::to_string(n) + " spheres is not allowed; allowed: 1-10000000");
  const Scene scene = bench_scene(n);
  const DrumGeometry geom = make_drum_geometry(scene);
  const Frame frame = bench_frame(scene, n);
  RenderOptions opt = base;
  opt.speed_max_m_s = render::speed_scale_m_s(scene);
  if (caption) opt.caption = render::caption_text(scene, "synthetic", frame.time_s);
  auto t0 = std::chrono::steady_clock::now();
  FrameRenderer renderer(w, h);
  const double setup_s = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  Image im = renderer.render(frame, geom, opt);
  const double first_s = seconds_since(t0);
  // Timed draws (upload, draw, glFinish, read-back and flip, overlays), then timed PNG writes.
  std::vector<double> draw, png;
  for (int k = 0; k < 5; ++k) {
    t0 = std::chrono::steady_clock::now();
    im = renderer.render(frame, geom, opt);
    draw.push_back(seconds_since(t0));
  }
  std::string path;
  if (!out_dir.empty()) {
    make_output_dir(out_dir);
    path = join_path(out_dir, "bench_" + std::to_string(n) + ".png");
  } else {
    path = (fs::temp_directory_path() / ("millsim_render_bench_" + std::to_string(::getpid()) + ".png")).string();
  }
  for (int k = 0; k < 5; ++k) {
    t0 = std::chrono::steady_clock::now();
    render::write_png(path, im);
    png.push_back(seconds_since(t0));
  }
  const auto bytes = fs::file_size(path);
  if (out_dir.empty()) fs::remove(path);
  std::printf("millsim render --bench: %d spheres (%d balls, %d coal) in the paper mill (R = 1.75 m, 24 lifters), %d x %d px, %s\n", n,
              frame.props->balls, n - frame.props->balls, w, h, base.color == render::ColorMode::Speed ? "speed colours" : "species colours");
  std::printf("  renderer: %s\n", renderer.gl_description().c_str());
  std::printf("  context and shaders %.1f ms; first draw (shader JIT) %.1f ms\n", 1e3 * setup_s, 1e3 * first_s);
  std::printf("  draw (upload, draw, finish, read-back, overlays), 5 runs:");
  for (double d : draw) std::printf(" %.1f", 1e3 * d);
  std::printf(" ms; median %.1f ms\n", 1e3 * median(draw));
  std::printf("  PNG write (encode + atomic file), 5 runs:");
  for (double d : png) std::printf(" %.1f", 1e3 * d);
  std::printf(" ms; median %.1f ms (%.0f kB)\n", 1e3 * median(png), bytes / 1024.0);
  std::printf("  draw + PNG median %.1f ms (goal < 200 ms)%s%s\n", 1e3 * (median(draw) + median(png)), out_dir.empty() ? "" : "; wrote ",
              out_dir.empty() ? "" : path.c_str());
  return 0;
}

}  // namespace
#endif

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
  opts.add_options()("width", "picture width. px", cxxopts::value<int>()->default_value("1280"))("height", "picture height. px",
                                                                                                 cxxopts::value<int>()->default_value("720"))(
      "color", "particle colours: species (steel grey, coal black) or speed (colour scale to sqrt((omega R)^2 + 2 g R))",
      cxxopts::value<std::string>()->default_value("species"))("slab", "draw only particles with |x| < M/2 (0 = all). m",
                                                               cxxopts::value<double>()->default_value("0"))(
      "no-caption", "no caption line (scene title, fill level, engine, simulated time)")(
      "animation",
      "also make DIR/NAME (.gif or .mp4) from the pictures in the order given, with ffmpeg or ImageMagick "
      "when installed (skipped with a note otherwise)",
      cxxopts::value<std::string>()->default_value(""))("fps", "pictures per second of the animation", cxxopts::value<double>()->default_value("10"))(
      "bench",
      "time the renderer on a synthetic frame of N spheres in the paper mill (5 draws, 5 PNG writes); "
      "--out, if given, keeps the picture",
      cxxopts::value<int>()->default_value("0"))("h,help", "print this help");
  opts.parse_positional({"frames"});
  opts.positional_help("FRAMEFILE...");
  auto r = parse_or_throw(opts, argc, argv);
  if (handle_help(opts, r)) return 0;

  // Options, checked before anything is written.
  const int w = r["width"].as<int>(), h = r["height"].as<int>();
  for (auto [name, v] : {std::pair{"--width", w}, std::pair{"--height", h}})
    if (v < 16 || v > 16384) throw InputError(std::string(name) + ": " + std::to_string(v) + " px is not allowed; allowed: 16-16384");
  RenderOptions base;
  base.color = render::parse_color_mode(r["color"].as<std::string>(), "--color");
  base.slab_m = r["slab"].as<double>();
  if (!std::isfinite(base.slab_m) || base.slab_m < 0)
    throw InputError("--slab: " + std::to_string(base.slab_m) + " m is not allowed; allowed: 0 (all) or a thickness > 0 m");
  const bool caption = !r.count("no-caption");
  // --bench keeps its picture only when --out is given.
  if (const int n = r["bench"].as<int>(); n != 0) return run_bench(n, w, h, base, caption, r.count("out") ? out_arg(r, "millsim render") : "");

  if (!r.count("frames")) throw InputError("millsim render: no FRAMEFILE given; allowed: .msf files from a run's frames/ folder");
  const std::string out_dir = out_arg(r, "millsim render");
  const std::string animation = r["animation"].as<std::string>();
  const double fps = r["fps"].as<double>();
  if (!animation.empty()) {
    const std::string ext = fs::path(animation).extension().string();
    if (ext != ".gif" && ext != ".mp4") throw InputError("--animation: '" + animation + "': allowed: a file name ending in .gif or .mp4");
    if (animation.find('/') != std::string::npos) throw InputError("--animation: '" + animation + "': allowed: a file name (it goes into --out)");
    if (!(fps > 0 && fps <= 100)) throw InputError("--fps: allowed: 0 < fps <= 100");
  }
  const auto files = r["frames"].as<std::vector<std::string> >();
  // Every file exists, starts as a frame file and gives a distinct picture name.
  std::set<std::string> names;
  for (const auto& path : files) {
    if (std::error_code ec; !fs::is_regular_file(path, ec))
      throw InputError(path + ": no such frame file" + (ec ? " (" + ec.message() + ")" : std::string()) +
                       "; allowed: .msf files written by millsim run");
    if (const std::string fn = fs::path(path).filename().string();
        fn.find(".tmp.") != std::string::npos && fn.find_first_not_of("0123456789", fn.rfind(".tmp.") + 5) == std::string::npos)
      throw InputError(path + ": a temporary file (.tmp.<pid>) of an unfinished write; allowed: the complete .msf files of a run");
    char magic[8] = {0};
    std::ifstream(path, std::ios::binary).read(magic, 8);
    if (std::string_view(magic, 8) != "MSFRAME1")
      throw InputError(path + ": not a millsim frame file (bad magic); allowed: a .msf file written by millsim run");
    if (!names.insert(fs::path(path).stem().string()).second)
      throw InputError(path + ": a second frame named '" + fs::path(path).stem().string() + "'; the pictures would overwrite each other");
  }

  // Frames of one run share their scene: parse it and build its drum once. Every frame is read and its
  // scene parsed before the output directory is made, so a refusal leaves nothing behind.
  std::map<std::string, std::pair<Scene, DrumGeometry> > scenes;
  std::vector<const std::pair<Scene, DrumGeometry>*> scene_of;
  for (const auto& path : files) {
    const StoredFrame s = read_frame_binary(path);
    if (s.scene_toml.empty()) throw InputError(path + ": the frame holds no scene; allowed: .msf files written by millsim run");
    auto it = scenes.find(s.scene_toml);
    if (it == scenes.end()) {
      Scene scene = load_scene_text(s.scene_toml, path + " (scene " + s.scene_name + ")");
      DrumGeometry geom = make_drum_geometry(scene);
      it = scenes.emplace(s.scene_toml, std::pair{std::move(scene), std::move(geom)}).first;
    }
    scene_of.push_back(&it->second);
  }
  FrameRenderer renderer(w, h);
  make_output_dir(out_dir);
  std::vector<std::string> written;
  for (size_t k = 0; k < files.size(); ++k) {
    const std::string& path = files[k];
    const StoredFrame s = read_frame_binary(path);
    const auto& [scene, geom] = *scene_of[k];
    RenderOptions opt = base;
    opt.speed_max_m_s = render::speed_scale_m_s(scene);
    if (caption) opt.caption = render::caption_text(scene, s.engine, s.frame.time_s);
    const std::string png = join_path(out_dir, fs::path(path).stem().string() + ".png");
    render::write_png(png, renderer.render(s.frame, geom, opt));
    std::cout << "wrote " << png << "\n";
    written.push_back(png);
  }
  if (!animation.empty()) {
    const AnimationResult a = make_animation(written, join_path(out_dir, animation), fps);
    if (a.written)
      std::cout << "wrote " << join_path(out_dir, animation) << " (" << a.tool << ", " << written.size() << " pictures)\n";
    else  // the pictures stay (each is complete); the animation asked for is not there, so the command failed
      throw RunError("--animation: " + join_path(out_dir, animation) + " was not written: " + a.note + " (the " + std::to_string(written.size()) +
                     " pictures are in " + out_dir + ")");
  }
  return 0;
#endif
}

}  // namespace millsim::app
