// The off-screen renderer on tiny frames with known answers: colours at sphere centres, occlusion,
// background, shell and lifters at the drum angle, orientation, slab, speed colours, determinism, the
// PNG writer and the snapshot clock.
#ifdef MILLSIM_HAVE_RENDER
#include <doctest/doctest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "engine/drum_geometry.h"
#include "render/bitmap_font.h"
#include "render/frame_renderer.h"
#include "render/image.h"
#include "render/palette.h"
#include "render/snapshotter.h"
#include "render/text.h"
#include "render/view_layout.h"

using namespace millsim;
using namespace millsim::render;
namespace fs = std::filesystem;

namespace {

/// A small drum: R = 0.2 m, 24 staves of 0.02 m, 4 lifter bars 0.03 m high and wide, a 0.1 m slice.
Scene tiny_scene() {
  Scene s = default_scene();
  s.name = "tiny";
  s.title = "tiny drum";
  s.mill.radius_m = 0.2;
  s.mill.shell_staves = 24;
  s.mill.stave_thickness_m = 0.02;
  s.mill.liner.lifters = 4, s.mill.liner.lifter_height_m = 0.03, s.mill.liner.lifter_width_m = 0.03;
  s.run.slice_length_m = 0.1;
  return s;
}

struct Sphere {
  Species species;
  double r, x, y, z;  // m
  double speed = 0;   // m/s along +y
};

/// A frame of the given spheres at drum angle phi.
Frame make_frame(const std::vector<Sphere>& spheres, double phi) {
  auto props = std::make_shared<ParticleProps>();
  Frame f;
  f.drum_angle_rad = phi;
  f.time_s = 0.25;
  for (const Sphere& s : spheres) {
    props->radius_m.push_back(s.r);
    props->mass_kg.push_back(1.0);
    props->inertia_kg_m2.push_back(0.4 * s.r * s.r);
    props->species.push_back(s.species);
    if (s.species == Species::Ball) props->balls++;
    f.position_m.emplace_back(s.x, s.y, s.z);
    f.velocity_m_s.emplace_back(0, s.speed, 0);
    f.omega_rad_s.emplace_back(0, 0, 0);
    f.contacts.push_back(0);
  }
  f.props = props;
  return f;
}

constexpr double kPhi = 0.3;  // drum angle of the test frame. rad

/// The test frame: a lone ball (left) and a lone coal particle (right); a ball in front of a coal particle
/// drawn after it (top), a coal particle in front of a ball drawn after it (left of the axis, lower).
std::vector<Sphere> test_spheres() {
  return {{Species::Ball, 0.025, -0.02, -0.08, -0.10}, {Species::Coal, 0.02, 0.0, 0.08, -0.10},   {Species::Ball, 0.02, 0.03, 0.0, 0.06},
          {Species::Coal, 0.02, -0.03, 0.015, 0.06},   {Species::Coal, 0.02, 0.03, -0.10, -0.01}, {Species::Ball, 0.02, -0.03, -0.085, -0.01}};
}

/// The pixel that holds the mill-frame point (y, z).
Rgb pixel_at(const Image& im, const ViewLayout& L, double y, double z) {
  const Eigen::Vector2d p = L.to_pixel(y, z);
  return im.at(int(std::floor(p.x())), int(std::floor(p.y())));
}

bool is_grey_ball(Rgb c) { return c[0] > 110 && c[0] < 190 && std::abs(int(c[0]) - int(c[2])) < 15 && std::abs(int(c[0]) - int(c[1])) < 15; }
bool is_coal(Rgb c) { return c[0] < 50 && c[1] < 50 && c[2] < 50; }

/// One renderer for the suite (the first draw compiles the shaders).
FrameRenderer& renderer() {
  static FrameRenderer r(320, 240);
  return r;
}

}  // namespace

TEST_SUITE("render") {
  TEST_CASE("a known frame: grey ball, black coal, occlusion by depth, background, interior, shell ring, lifters at the drum angle") {
    const Scene scene = tiny_scene();
    const DrumGeometry geom = make_drum_geometry(scene);
    const Frame f = make_frame(test_spheres(), kPhi);
    const RenderOptions opt;
    const Image im = renderer().render(f, geom, opt);
    const ViewLayout L = make_view_layout(geom, 320, 240, opt);
    REQUIRE(im.width == 320);
    REQUIRE(im.height == 240);
    REQUIRE(im.rgb.size() == 320u * 240u * 3u);
    // Orientation: y to the right, z up (the frame of docs/frame.md with +x towards the viewer).
    CHECK(L.to_pixel(-0.1, 0).x() < 160);
    CHECK(L.to_pixel(0, -0.1).y() > 120);
    // Sphere centres: a lit steel ball is mid grey, coal near-black.
    const Rgb ball = pixel_at(im, L, -0.08, -0.10), coal = pixel_at(im, L, 0.08, -0.10);
    INFO("ball " << int(ball[0]) << "," << int(ball[1]) << "," << int(ball[2]) << " coal " << int(coal[0]) << "," << int(coal[1]) << ","
                 << int(coal[2]));
    CHECK(is_grey_ball(ball));
    CHECK(is_coal(coal));
    // Lit like a sphere: the rim is darker than the centre, the upper-left side (towards the light) brighter.
    CHECK(pixel_at(im, L, -0.08 + 0.022, -0.10)[0] < ball[0]);
    CHECK(pixel_at(im, L, -0.08 - 0.008, -0.10 + 0.012)[0] > ball[0]);
    // Occlusion: where a front sphere overlaps one behind it, the front one shows whatever the drawing order.
    CHECK(is_grey_ball(pixel_at(im, L, 0.0075, 0.06)));  // ball in front, coal behind drawn later
    CHECK(is_coal(pixel_at(im, L, -0.0925, -0.01)));     // coal in front, ball behind drawn later
    CHECK(is_coal(pixel_at(im, L, 0.03, 0.06)));         // the part of the coal behind that is not covered
    // Background outside the drum, the back end wall inside it.
    CHECK(im.at(1, 1) == palette::kBackground);
    CHECK(im.at(318, 238) == palette::kBackground);
    CHECK(pixel_at(im, L, 0.0, 0.0) == palette::kInterior);
    // The shell ring: the centre of stave 0 (shell angle 0 at drum angle 0) now at angle phi.
    const double rs = 0.2 + 0.01;
    const Eigen::Vector3d s0 = rs * radial_dir(kPhi), s1 = rs * radial_dir(kPhi + std::numbers::pi);
    CHECK(pixel_at(im, L, s0.y(), s0.z()) == palette::kStave);
    CHECK(pixel_at(im, L, s1.y(), s1.z()) == palette::kStave);
    // Lifters: bar 0 at shell angle pi/4 at drum angle 0 lies at pi/4 + phi (turned towards -y) ...
    const double rl = 0.2 - 0.015;
    const Eigen::Vector3d l0 = rl * radial_dir(std::numbers::pi / 4 + kPhi), l0_wrong = rl * radial_dir(std::numbers::pi / 4 - kPhi);
    CHECK(pixel_at(im, L, l0.y(), l0.z()) == palette::kLifter);
    CHECK(l0.y() < 0);
    // ... and not at pi/4 - phi, where the drum turned the other way would have put it.
    CHECK(pixel_at(im, L, l0_wrong.y(), l0_wrong.z()) == palette::kInterior);
  }

  TEST_CASE("a lifter thinner than the picture's pixels is drawn 10 px across, its base on the shell") {
    // The paper's 1.9 cm bars in a 3.5 m mill are 3 px in a study panel (issue 38: invisible specks): here bars
    // of 2 x 4 mm in the 0.2 m drum, about 1 and 2 px at 320 x 240.
    Scene scene = tiny_scene();
    scene.mill.liner.lifters = 4, scene.mill.liner.lifter_height_m = 0.002, scene.mill.liner.lifter_width_m = 0.004;
    const DrumGeometry geom = make_drum_geometry(scene);
    const Frame f = make_frame({}, kPhi);
    const RenderOptions opt;
    const Image im = renderer().render(f, geom, opt);
    const ViewLayout L = make_view_layout(geom, 320, 240, opt);
    REQUIRE(0.002 * L.px_per_m < 2);
    const double px = 1 / L.px_per_m, a = std::numbers::pi / 4 + kPhi;  // bar 0 at pi/4 at drum angle 0
    // From the shell's inner face inwards along the bar's centre line: lifter for ~10 px, then the interior.
    const auto at = [&](double depth_px, double side_px) {
      const Eigen::Vector3d p = (0.2 - depth_px * px) * radial_dir(a) + side_px * px * tangential_dir(a);
      return pixel_at(im, L, p.y(), p.z());
    };
    CHECK(at(1.5, 0) == palette::kLifter);
    CHECK(at(8, 0) == palette::kLifter);
    CHECK(at(8, 3.5) == palette::kLifter);  // 10 px wide as well
    CHECK(at(14, 0) == palette::kInterior);
    CHECK(at(5, 9) == palette::kInterior);
  }

  TEST_CASE("the same frame renders to the same bytes twice, and to the same PNG bytes") {
    const DrumGeometry geom = make_drum_geometry(tiny_scene());
    const Frame f = make_frame(test_spheres(), kPhi);
    RenderOptions opt;
    opt.caption = "tiny drum | fill 0 % | test | t = 0.250 s";
    const Image a = renderer().render(f, geom, opt);
    const Image b = renderer().render(f, geom, opt);
    CHECK(a.rgb == b.rgb);
    CHECK(encode_png(a) == encode_png(b));
    // A second renderer instance gives the same bytes too.
    FrameRenderer other(320, 240);
    CHECK(other.render(f, geom, opt).rgb == a.rgb);
  }

  TEST_CASE("speed colouring changes a fast sphere's colour and draws a colour bar") {
    const DrumGeometry geom = make_drum_geometry(tiny_scene());
    std::vector<Sphere> sp = test_spheres();
    sp[0].speed = 3.0;  // the lone ball, fast
    const Frame f = make_frame(sp, kPhi);
    RenderOptions species, speed;
    speed.color = ColorMode::Speed;
    speed.speed_max_m_s = 3.0;
    const Image a = renderer().render(f, geom, species), b = renderer().render(f, geom, speed);
    const ViewLayout La = make_view_layout(geom, 320, 240, species), Lb = make_view_layout(geom, 320, 240, speed);
    // At 16:9 the drum stays in the same place with and without the colour bar.
    CHECK(make_view_layout(geom, 1280, 720, species).px_per_m == doctest::Approx(make_view_layout(geom, 1280, 720, speed).px_per_m));
    const Rgb fast = pixel_at(b, Lb, -0.08, -0.10), slow = pixel_at(b, Lb, 0.08, -0.10);
    INFO("fast " << int(fast[0]) << "," << int(fast[1]) << "," << int(fast[2]) << " slow " << int(slow[0]) << "," << int(slow[1]) << ","
                 << int(slow[2]));
    CHECK(fast != pixel_at(a, La, -0.08, -0.10));
    // Top of the scale is yellow (red and green well above blue); at rest dark violet (blue above green).
    CHECK(fast[1] > fast[2] + 60);
    CHECK(fast[0] > fast[2] + 60);
    CHECK(slow[2] > slow[1]);
    // The bar: yellow at the top, violet at the bottom.
    REQUIRE(!Lb.color_bar.empty());
    const Rgb top = b.at((Lb.color_bar.x0 + Lb.color_bar.x1) / 2, Lb.color_bar.y0 + 1);
    const Rgb bottom = b.at((Lb.color_bar.x0 + Lb.color_bar.x1) / 2, Lb.color_bar.y1 - 2);
    CHECK(top[1] > 200);
    CHECK(bottom[2] > bottom[1]);
  }

  TEST_CASE("a thin slab hides particles outside |x| < slab/2") {
    const DrumGeometry geom = make_drum_geometry(tiny_scene());
    const Frame f = make_frame({{Species::Ball, 0.02, 0.04, 0.0, -0.1}, {Species::Ball, 0.02, 0.0, 0.0, 0.1}}, 0.0);
    RenderOptions opt;
    opt.slab_m = 0.05;
    const Image im = renderer().render(f, geom, opt);
    const ViewLayout L = make_view_layout(geom, 320, 240, opt);
    CHECK(pixel_at(im, L, 0.0, -0.1) == palette::kInterior);
    CHECK(is_grey_ball(pixel_at(im, L, 0.0, 0.1)));
  }

  TEST_CASE("a sphere wider than the largest GL point is drawn whole (instanced quads)") {
    const DrumGeometry geom = make_drum_geometry(tiny_scene());
    const Frame f = make_frame({{Species::Ball, 0.1, 0.0, 0.0, 0.0}}, 0.0);
    FrameRenderer big(1280, 720);
    const RenderOptions opt;
    const ViewLayout L = make_view_layout(geom, 1280, 720, opt);
    REQUIRE(2 * 0.1 * L.px_per_m > 256);
    const Image im = big.render(f, geom, opt);
    CHECK(is_grey_ball(pixel_at(im, L, 0.0, 0.0)));
    CHECK(pixel_at(im, L, -0.06, 0.06) != palette::kInterior);  // 0.85 r from the centre, towards the light
    CHECK(pixel_at(im, L, 0.0, -0.097) != palette::kInterior);
    CHECK(pixel_at(im, L, 0.0, -0.104) == palette::kInterior);
  }

  TEST_CASE("caption text, font and tiling") {
    Scene s = tiny_scene();
    CHECK(caption_text(s, "bullet", 1.5) == "tiny drum | balls only | bullet | t = 1.500 s");
    s.coal.present = true;
    s.coal.fill_fraction = 0.15;
    CHECK(caption_text(s, "dem", -0.25) == "tiny drum | fill 15 % | dem | t = -0.250 s (settling)");
    // 'A' has its apex at the top middle and a full bar at row 3; ' ' is empty; unknown bytes draw as '?'.
    CHECK(glyph_pixel('A', 2, 0));
    CHECK(!glyph_pixel('A', 0, 0));
    for (int c = 0; c < 5; ++c) CHECK(glyph_pixel('A', c, 3));
    for (int row = 0; row < kGlyphHeight; ++row)
      for (int c = 0; c < kGlyphWidth; ++c) CHECK(!glyph_pixel(' ', c, row));
    CHECK(glyph_pixel('\x7f', 2, 6) == glyph_pixel('?', 2, 6));
    CHECK(text_width_px("abc", 2) == (3 * kGlyphAdvance - 1) * 2);
    // The caption appears in its band as dark text on the background, starting at its left.
    const DrumGeometry geom = make_drum_geometry(s);
    RenderOptions opt;
    opt.caption = "HHHH";
    const Image im = renderer().render(make_frame({}, 0.0), geom, opt);
    const ViewLayout L = make_view_layout(geom, 320, 240, opt);
    REQUIRE(!L.caption.empty());
    int dark_left = 0, dark_right = 0;
    for (int y = L.caption.y0; y < L.caption.y1; ++y)
      for (int x = 0; x < 320; ++x) (x < 3 * L.text_scale + text_width_px_at("HHHH", L.text_scale) ? dark_left : dark_right) += im.at(x, y)[0] < 100;
    CHECK(dark_left > 20);
    CHECK(dark_right == 0);
    CHECK(im.at(1, 1) == palette::kBackground);
    // Tiling: widths and gap add up, the tallest sets the height, each image lands in place.
    const Image t = tile_horizontally({Image::filled(3, 2, {1, 2, 3}), Image::filled(4, 5, {9, 9, 9})}, 2, {0, 0, 0});
    CHECK(t.width == 9);
    CHECK(t.height == 5);
    CHECK(t.at(0, 0) == Rgb{1, 2, 3});
    CHECK(t.at(0, 3) == Rgb{0, 0, 0});
    CHECK(t.at(3, 0) == Rgb{0, 0, 0});
    CHECK(t.at(5, 4) == Rgb{9, 9, 9});
    // A 2 x 2 grid: cells as wide and tall as the largest image, row by row, the gap between them.
    const Image g =
        tile_grid({Image::filled(3, 2, {1, 1, 1}), Image::filled(4, 5, {2, 2, 2}), Image::filled(2, 2, {3, 3, 3}), Image::filled(4, 4, {4, 4, 4})}, 2,
                  1, {0, 0, 0});
    CHECK(g.width == 9);
    CHECK(g.height == 11);
    CHECK(g.at(0, 0) == Rgb{1, 1, 1});
    CHECK(g.at(4, 0) == Rgb{0, 0, 0});  // the gap
    CHECK(g.at(5, 4) == Rgb{2, 2, 2});
    CHECK(g.at(1, 6) == Rgb{3, 3, 3});
    CHECK(g.at(8, 9) == Rgb{4, 4, 4});
    CHECK(g.at(3, 6) == Rgb{0, 0, 0});  // the cell right of the small image
  }

  TEST_CASE("text: UTF-8 with theta and degree glyphs, the same pixels every time, in DejaVu Sans when built with FreeType") {
    CHECK(decode_utf8("θ = 3°") == std::u32string{U'\u03B8', U' ', U'=', U' ', U'3', U'\u00B0'});
    CHECK(decode_utf8("a\xff") == std::u32string{U'a', U'\uFFFD'});
#ifdef MILLSIM_HAVE_TRUETYPE
    CHECK(text_is_truetype());
    CHECK(text_font_description().find("DejaVu Sans") != std::string::npos);
#else
    CHECK(!text_is_truetype());
#endif
    // The same text twice gives the same pixels; θ and ° are glyphs of their own, not the missing-glyph
    // box or '?'.
    const auto draw = [](const std::string& t) {
      Image im = Image::filled(120, 40, palette::kBackground);
      draw_label(im, 2, 2, t, palette::kText, 2);
      return im.rgb;
    };
    CHECK(draw("θ_B = 331.7°") == draw("θ_B = 331.7°"));
    CHECK(draw("θ") != draw("?"));
    CHECK(draw("°") != draw("?"));
    CHECK(draw("θ") != draw("\u2603"));  // a snowman: missing in both fonts
    CHECK(draw("θ") != Image::filled(120, 40, palette::kBackground).rgb);
    // The bitmap fallback has θ and ° too.
    CHECK(glyph_pixel(U'\u03B8', 0, 3));
    CHECK(glyph_pixel(U'\u00B0', 1, 0));
    CHECK(glyph_pixel(U'\u2603', 2, 6) == glyph_pixel('?', 2, 6));
    CHECK(text_width_px("θ°", 1) == 2 * kGlyphAdvance - 1);
  }

  TEST_CASE("annotations: a species key, a scale bar of a nice length and a clockwise rotation arrow where the layout puts them") {
    CHECK(nice_scale_bar_m(1.75) == doctest::Approx(0.5));
    CHECK(nice_scale_bar_m(0.25) == doctest::Approx(0.05));
    CHECK(nice_scale_bar_m(0.2) == doctest::Approx(0.05));
    CHECK(nice_scale_bar_m(0.7) == doctest::Approx(0.2));
    const DrumGeometry geom = make_drum_geometry(tiny_scene());
    RenderOptions plain, annotated;
    annotated.species_key = true;
    annotated.scale_bar_m = 0.05;
    annotated.rotation_arrow = true;
    FrameRenderer wide(480, 240);
    const Frame f = make_frame(test_spheres(), kPhi);
    const Image a = wide.render(f, geom, plain), b = wide.render(f, geom, annotated);
    const ViewLayout La = make_view_layout(geom, 480, 240, plain), Lb = make_view_layout(geom, 480, 240, annotated);
    CHECK(La.species_key.empty());
    CHECK(La.scale_bar.empty());
    CHECK(La.arrow_radius_px == 0);
    CHECK(Lb.px_per_m == doctest::Approx(La.px_per_m));  // the drum does not move
    // The key: a lit grey swatch, then a near-black one, on the background.
    REQUIRE(!Lb.species_key.empty());
    const int line = text_line_height_px(Lb.text_scale), pad = 3 * Lb.text_scale;
    const int sx = Lb.species_key.x0 + line / 2;
    CHECK(is_grey_ball(b.at(sx, Lb.species_key.y0 + line / 2)));
    CHECK(is_coal(b.at(sx, Lb.species_key.y0 + line + pad + line / 2)));
    CHECK(a.at(sx, Lb.species_key.y0 + line / 2) == palette::kBackground);
    // The scale bar: 0.05 m long at the layout's scale, drawn in the text colour.
    REQUIRE(!Lb.scale_bar.empty());
    CHECK(Lb.scale_bar.x1 - Lb.scale_bar.x0 == int(std::lround(0.05 * Lb.px_per_m)));
    CHECK(b.at((Lb.scale_bar.x0 + Lb.scale_bar.x1) / 2, Lb.scale_bar.y1 - 1) == palette::kText);
    // The arrow: on its arc at the axis's level right of the drum, and its head below (clockwise: the
    // right side of the drum moves down).
    REQUIRE(Lb.arrow_radius_px > 0);
    CHECK(Lb.arrow_from_deg > Lb.arrow_to_deg);
    const int ax = int(Lb.axis_col + Lb.arrow_radius_px), ay = int(Lb.axis_row);
    CHECK(b.at(ax, ay) == palette::kText);
    CHECK(a.at(ax, ay) == palette::kBackground);
    // Inside the head, near its base (the head is 0.75 of a line long and ends at arrow_to_deg).
    const double in_head = Lb.arrow_to_deg * std::numbers::pi / 180 + 0.6 * 0.75 * line / Lb.arrow_radius_px;
    const Eigen::Vector2d head(Lb.axis_col + Lb.arrow_radius_px * std::cos(in_head), Lb.axis_row - Lb.arrow_radius_px * std::sin(in_head));
    CHECK(head.y() > ay + 0.3 * Lb.arrow_radius_px);
    CHECK(b.at(int(head.x()), int(head.y()))[0] < 100);
    // The same options give the same bytes.
    CHECK(wide.render(f, geom, annotated).rgb == b.rgb);
  }

  TEST_CASE("the snapshotter writes a picture whenever simulated time passes a multiple of every_s, as the renderer draws it") {
    Scene s = tiny_scene();
    s.outputs.snapshots.enabled = true;
    s.outputs.snapshots.every_s = 0.01;
    s.outputs.snapshots.width_px = 64;
    s.outputs.snapshots.height_px = 48;
    const DrumGeometry geom = make_drum_geometry(s);
    const fs::path dir = fs::temp_directory_path() / ("millsim_test_render_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    RunContext ctx{s, geom, EngineInfo{"test", "float64", 1, 0.003, "scene", ""}, dir.string()};
    Frame f = make_frame(test_spheres(), 0.0);
    Snapshotter snap;
    // Steps of 3 ms from t = -0.02 s to 0.049 s pass -0.02, -0.01, 0, 0.01, 0.02, 0.03, 0.04: 7 pictures.
    f.time_s = -0.02;
    snap.begin(ctx, f);
    Frame last_written;
    for (int k = 1; k <= 23; ++k) {
      f.time_s = -0.02 + 0.003 * k;
      f.drum_angle_rad = 0.1 * k;
      snap.observe(f);
      if (k == 20) last_written = f;  // t = 0.04 s: the 7th picture
    }
    Measurements j;
    snap.finish(j, false);
    CHECK(j.count("snapshots_written") == 7);
    CHECK(fs::exists(dir / "snapshots" / "frame_000000.png"));
    CHECK(fs::exists(dir / "snapshots" / "frame_000006.png"));
    CHECK(!fs::exists(dir / "snapshots" / "frame_000007.png"));
    // The file is the renderer's picture with the scene's options and caption, as PNG.
    RenderOptions opt = options_from_scene(s);
    opt.caption = caption_text(s, "test", last_written.time_s);
    FrameRenderer small(64, 48);
    const std::vector<std::uint8_t> expect = encode_png(small.render(last_written, geom, opt));
    std::ifstream in(dir / "snapshots" / "frame_000006.png", std::ios::binary);
    const std::vector<std::uint8_t> got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(got == expect);
    // No temporary files are left behind.
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir / "snapshots")) files += e.path().extension() == ".png" ? 1 : 100;
    CHECK(files == 7);
    fs::remove_all(dir);
  }
}
#endif
