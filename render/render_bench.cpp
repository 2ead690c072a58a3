#include "render/render_bench.h"

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "engine/drum_geometry.h"
#include "render/frame_renderer.h"
#include "render/image.h"
#include "util/error.h"
#include "util/output.h"
#include "util/random.h"
#include "util/stats.h"

namespace fs = std::filesystem;

namespace millsim::render {
namespace {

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

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Where the bench writes its picture: out_dir/bench_N.png (out_dir made), or a temporary file when out_dir is "".
std::string bench_png_path(int n, const std::string& out_dir) {
  if (out_dir.empty()) return (fs::temp_directory_path() / ("millsim_render_bench_" + std::to_string(::getpid()) + ".png")).string();
  make_output_dir(out_dir);
  return join_path(out_dir, "bench_" + std::to_string(n) + ".png");
}

/// What the bench measured.
struct BenchTimes {
  std::string gl_description;       ///< the renderer's GL version and renderer string
  double setup_s = 0, first_s = 0;  ///< context and shaders; the first draw (shader JIT). s
  std::vector<double> draw, png;    ///< the timed draws and PNG writes. s
  std::string png_path;             ///< the picture written
  std::uintmax_t png_bytes = 0;     ///< its size. bytes
};

/// Times the renderer on `frame`: setup, a first draw, 5 draws; then 5 PNG writes of the picture to
/// bench_png_path(the frame's spheres, out_dir).
BenchTimes time_renderer(const Frame& frame, const DrumGeometry& geom, int w, int h, const RenderOptions& opt, const std::string& out_dir) {
  BenchTimes t;
  auto t0 = std::chrono::steady_clock::now();
  FrameRenderer renderer(w, h);
  t.setup_s = seconds_since(t0);
  t.gl_description = renderer.gl_description();
  t0 = std::chrono::steady_clock::now();
  Image im = renderer.render(frame, geom, opt);
  t.first_s = seconds_since(t0);
  // Timed draws (upload, draw, glFinish, read-back and flip, overlays), then timed PNG writes.
  for (int k = 0; k < 5; ++k) {
    t0 = std::chrono::steady_clock::now();
    im = renderer.render(frame, geom, opt);
    t.draw.push_back(seconds_since(t0));
  }
  t.png_path = bench_png_path(int(frame.size()), out_dir);
  for (int k = 0; k < 5; ++k) {
    t0 = std::chrono::steady_clock::now();
    write_png(t.png_path, im);
    t.png.push_back(seconds_since(t0));
  }
  t.png_bytes = fs::file_size(t.png_path);
  return t;
}

}  // namespace

void run_render_bench(int n, int w, int h, const RenderOptions& base, bool caption, const std::string& out_dir) {
  if (n < 1 || n > 10'000'000) throw InputError("--bench: " + std::to_string(n) + " spheres is not allowed; allowed: 1-10000000");
  const Scene scene = bench_scene(n);
  const DrumGeometry geom = make_drum_geometry(scene);
  const Frame frame = bench_frame(scene, n);
  RenderOptions opt = base;
  opt.speed_max_m_s = speed_scale_m_s(scene);
  if (caption) opt.caption = caption_text(scene, "synthetic", frame.time_s);
  const BenchTimes t = time_renderer(frame, geom, w, h, opt, out_dir);
  if (out_dir.empty()) fs::remove(t.png_path);
  std::printf("millsim render --bench: %d spheres (%d balls, %d coal) in the paper mill (R = 1.75 m, 24 lifters), %d x %d px, %s\n", n,
              frame.props->balls, n - frame.props->balls, w, h, base.color == ColorMode::Speed ? "speed colours" : "species colours");
  std::printf("  renderer: %s\n", t.gl_description.c_str());
  std::printf("  context and shaders %.1f ms; first draw (shader JIT) %.1f ms\n", 1e3 * t.setup_s, 1e3 * t.first_s);
  std::printf("  draw (upload, draw, finish, read-back, overlays), 5 runs:");
  for (double d : t.draw) std::printf(" %.1f", 1e3 * d);
  std::printf(" ms; median %.1f ms\n", 1e3 * median(t.draw));
  std::printf("  PNG write (encode + atomic file), 5 runs:");
  for (double d : t.png) std::printf(" %.1f", 1e3 * d);
  std::printf(" ms; median %.1f ms (%.0f kB)\n", 1e3 * median(t.png), t.png_bytes / 1024.0);
  std::printf("  draw + PNG median %.1f ms (goal < 200 ms)%s%s\n", 1e3 * (median(t.draw) + median(t.png)), out_dir.empty() ? "" : "; wrote ",
              out_dir.empty() ? "" : t.png_path.c_str());
}

}  // namespace millsim::render
