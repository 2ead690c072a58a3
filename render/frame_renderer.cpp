#include "render/frame_renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "render/annotations.h"
#include "render/color_map.h"
#include "render/gl_context.h"
#include "render/palette.h"
#include "render/view_layout.h"
#include "util/error.h"

namespace millsim::render {
namespace {

// Walls and the interior: positions (y, z, x) in metres, flat colour.
constexpr const char* kFlatVertex = R"(#version 330 core
layout(location = 0) in vec3 a_pos;    // (y, z, x), m
layout(location = 1) in vec3 a_color;
uniform vec2 u_scale;                  // NDC per metre in y and z
uniform vec2 u_offset;                 // NDC of the mill axis
uniform float u_depth;                 // NDC depth per metre of x (x towards the viewer is nearer)
out vec3 v_color;
void main() {
  gl_Position = vec4(a_pos.xy * u_scale + u_offset, -a_pos.z * u_depth, 1.0);
  v_color = a_color;
}
)";

constexpr const char* kFlatFragment = R"(#version 330 core
in vec3 v_color;
out vec4 o_color;
void main() { o_color = vec4(v_color, 1.0); }
)";

// Sphere impostors: one GL point per sphere (or, past the largest point size, an instanced quad). The
// fragment shader finds the pixel's place on the sphere's disc, lights the normal there and writes the
// depth of the sphere's surface.
constexpr const char* kSphereVertex = R"(#version 330 core
layout(location = 0) in vec3 a_pos;    // centre (y, z, x), m
layout(location = 1) in float a_radius;// m
layout(location = 2) in vec3 a_color;
layout(location = 3) in float a_shine; // specular strength
uniform vec2 u_scale;
uniform vec2 u_offset;
uniform float u_depth;
uniform vec2 u_viewport;               // px
uniform float u_px_per_m;
uniform bool u_quad;                   // false: GL_POINTS; true: instanced 4-vertex strips
flat out vec2 v_center;                // window position of the centre, px
flat out float v_rpx;                  // radius, px
flat out vec3 v_color;
flat out float v_shine;
flat out float v_zc;                   // NDC depth of the centre
flat out float v_zr;                   // NDC depth of one radius
void main() {
  vec2 ndc = a_pos.xy * u_scale + u_offset;
  v_center = (ndc * 0.5 + 0.5) * u_viewport;
  v_rpx = max(a_radius * u_px_per_m, 0.7);
  v_zc = -a_pos.z * u_depth;
  v_zr = a_radius * u_depth;
  v_color = a_color;
  v_shine = a_shine;
  if (u_quad) {
    vec2 corner = vec2((gl_VertexID & 1) != 0 ? 1.0 : -1.0, (gl_VertexID & 2) != 0 ? 1.0 : -1.0);
    ndc += corner * (v_rpx + 1.0) * 2.0 / u_viewport;
    gl_PointSize = 1.0;
  } else {
    gl_PointSize = 2.0 * v_rpx + 1.0;  // the disc and half a pixel round it
  }
  gl_Position = vec4(ndc, v_zc, 1.0);
}
)";

constexpr const char* kSphereFragment = R"(#version 330 core
flat in vec2 v_center;
flat in float v_rpx;
flat in vec3 v_color;
flat in float v_shine;
flat in float v_zc;
flat in float v_zr;
uniform vec3 u_light;                  // unit direction towards the light (right, up, towards the viewer)
uniform vec3 u_half;                   // unit half vector between the light and the viewer
out vec4 o_color;
void main() {
  vec2 d = (gl_FragCoord.xy - v_center) / v_rpx;
  float r2 = dot(d, d);
  if (r2 > 1.0) discard;
  vec3 n = vec3(d, sqrt(1.0 - r2));
  float diffuse = max(dot(n, u_light), 0.0);
  float specular = v_shine * pow(max(dot(n, u_half), 0.0), 40.0);
  o_color = vec4(min(v_color * (0.30 + 0.70 * diffuse) + vec3(specular), vec3(1.0)), 1.0);
  gl_FragDepth = 0.5 * (v_zc - n.z * v_zr) + 0.5;
}
)";

// Specular strength of steel, coal and speed-coloured spheres.
constexpr float kShineBall = 0.35f, kShineCoal = 0.15f, kShineSpeed = 0.20f;
// Floats per vertex of the wall and sphere buffers.
constexpr int kFlatFloats = 6, kSphereFloats = 8;

GLuint compile(GLenum kind, const char* src, const char* name) {
  GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw RunError(std::string("renderer: the ") + name + " shader does not compile: " + log);
  }
  return s;
}

GLuint link_program(const char* vs, const char* fs, const char* name) {
  const GLuint v = compile(GL_VERTEX_SHADER, vs, name), f = compile(GL_FRAGMENT_SHADER, fs, name);
  GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    throw RunError(std::string("renderer: the ") + name + " program does not link: " + log);
  }
  return p;
}

// Sets up float attributes `sizes` (locations 0, 1, ...) interleaved in the bound buffer.
void float_attributes(std::initializer_list<int> sizes, int stride_floats, GLuint divisor) {
  GLuint loc = 0;
  std::size_t offset = 0;
  for (int n : sizes) {
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, n, GL_FLOAT, GL_FALSE, GLsizei(stride_floats * sizeof(float)), reinterpret_cast<const void*>(offset * sizeof(float)));
    glVertexAttribDivisor(loc, divisor);
    offset += std::size_t(n);
    ++loc;
  }
}

void push_color(std::vector<float>& v, Rgb c) {
  for (int k = 0; k < 3; ++k) v.push_back(c[k] / 255.0f);
}

// Two triangles of the quad p0 p1 p2 p3 (in order round it) at axial position x.
void push_quad(std::vector<float>& v, const Eigen::Vector3d (&p)[4], double x, Rgb c) {
  for (int i : {0, 1, 2, 0, 2, 3}) {
    v.insert(v.end(), {float(p[i].y()), float(p[i].z()), float(x)});
    push_color(v, c);
  }
}

// A lifter seen along the axis: the rectangle of its four long edges at the drum angle, at the box's front
// face (nearest the viewer). Its part inside the shell (from shell_r_m, the staves' inner face, in to its
// face) is drawn at least 2 min_half_m deep, and the bar at least 2 min_half_m wide (a 1.9 cm bar of a 3.5 m
// mill is 3 px in a study panel: a speck under the stave ring); the part in the stave stays as it is.
void push_lifter(std::vector<float>& v, const DrumBox& b, double phi, double shell_r_m, double min_half_m, Rgb c) {
  const double a = b.angle_rad + phi, outer = b.center_radius_m + b.half_radial_m;
  const double inner = std::min(b.inner_radius_m(), shell_r_m - 2 * min_half_m);
  const double ht = std::max(b.half_tangential_m, min_half_m), hr = 0.5 * (outer - inner);
  const Eigen::Vector3d ctr = 0.5 * (outer + inner) * radial_dir(a), t = ht * tangential_dir(a), r = hr * radial_dir(a);
  const Eigen::Vector3d p[4] = {ctr - t - r, ctr + t - r, ctr + t + r, ctr - t + r};
  push_quad(v, p, b.half_axial_m, c);
}

// A stave seen along the axis as its sector of the shell's polygon ring: from the inner face to the outer
// face, between the angles halfway to its neighbours (the boxes themselves overlap inside and leave
// wedge gaps outside), at the box's front face.
void push_stave(std::vector<float>& v, const DrumBox& b, double phi, int staves, Rgb c) {
  const double half = std::numbers::pi / staves, a = b.angle_rad + phi;
  const double r_in = b.inner_radius_m() / std::cos(half), r_out = (b.center_radius_m + b.half_radial_m) / std::cos(half);
  const Eigen::Vector3d p[4] = {r_in * radial_dir(a - half), r_in * radial_dir(a + half), r_out * radial_dir(a + half), r_out * radial_dir(a - half)};
  push_quad(v, p, b.half_axial_m, c);
}

// Depth range: everything drawn lies within |x| < the returned half-depth. m
double depth_range_m(const Frame& f, const DrumGeometry& geom) {
  double wall_x = geom.half_length_m;
  for (const auto* boxes : {&geom.staves, &geom.lifters})
    for (const DrumBox& b : *boxes) wall_x = std::max(wall_x, b.half_axial_m);
  double depth_m = wall_x;
  for (std::size_t i = 0; i < f.size(); ++i) depth_m = std::max(depth_m, std::abs(f.position_m[i].x()) + f.props->radius_m[i]);
  return 1.05 * depth_m + 1e-6;
}

// Walls: the back end wall (a disc behind everything), then the staves, then the lifters in front, at least
// kMinLifterPx across.
constexpr double kMinLifterPx = 10;
std::vector<float> wall_vertices(const DrumGeometry& geom, double phi, double depth_m, double px_per_m) {
  std::vector<float> walls;
  const int disc_segments = 4 * std::max<int>(int(geom.staves.size()), 32);
  const double disc_r = geom.shell_corner_radius_m() + 0.5 * geom.stave_thickness_m;
  for (int k = 0; k < disc_segments; ++k) {
    const double a0 = 2 * std::numbers::pi * k / disc_segments, a1 = 2 * std::numbers::pi * (k + 1) / disc_segments;
    const Eigen::Vector3d p[4] = {Eigen::Vector3d::Zero(), disc_r * radial_dir(a0), disc_r * radial_dir(a1), Eigen::Vector3d::Zero()};
    push_quad(walls, p, -0.99 * depth_m, palette::kInterior);
  }
  for (const DrumBox& b : geom.staves) push_stave(walls, b, phi, int(geom.staves.size()), palette::kStave);
  // A mesh liner: its section at x = 0, each segment filled out to the disc's rim; its relief (lifters, wave
  // crests: more than 1 mm inside R) in the lifters' colour.
  const Eigen::Matrix3d turn = drum_rotation(phi);
  for (const Eigen::Vector4d& seg : geom.mesh_section()) {
    const Eigen::Vector3d u = turn * Eigen::Vector3d(0, seg[0], seg[1]), v = turn * Eigen::Vector3d(0, seg[2], seg[3]);
    const bool relief = 0.5 * (u.norm() + v.norm()) < geom.radius_m - 1e-3;
    const Eigen::Vector3d p[4] = {u, v, disc_r * v.normalized(), disc_r * u.normalized()};
    push_quad(walls, p, geom.half_length_m, relief ? palette::kLifter : palette::kStave);
  }
  for (const DrumBox& b : geom.lifters) {
    // Where the bar comes out of the shell: the staves' inner face (a drum without staves: the bar's outer face).
    const double shell_r = geom.staves.empty() ? b.center_radius_m + b.half_radial_m : geom.staves.front().inner_radius_m();
    push_lifter(walls, b, phi, shell_r, 0.5 * kMinLifterPx / px_per_m, palette::kLifter);
  }
  return walls;
}

// Top of the speed colour scale: the options' scale, else the frame's fastest particle; 0 without speed colours. m/s
double speed_top_m_s(const Frame& f, const RenderOptions& opt) {
  if (opt.color != ColorMode::Speed) return 0.0;
  if (opt.speed_max_m_s > 0) return opt.speed_max_m_s;
  double m = 0;
  for (const auto& v : f.velocity_m_s) m = std::max(m, v.norm());
  return std::max(m, 1e-3);
}

// Sphere vertices (y, z, x, radius, r, g, b, shine) of the particles in the slab, coloured by species or
// speed: `points` for those a GL point of at most max_point_px draws, `quads` for the wider ones.
void sphere_vertices(const Frame& f, const RenderOptions& opt, double v_max, double px_per_m, float max_point_px, std::vector<float>& points,
                     std::vector<float>& quads) {
  const bool speed = opt.color == ColorMode::Speed;
  points.reserve(f.size() * kSphereFloats);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Eigen::Vector3d& x = f.position_m[i];
    if (opt.slab_m > 0 && std::abs(x.x()) >= 0.5 * opt.slab_m) continue;
    const double r = f.props->radius_m[i];
    const bool ball = f.props->species[i] == Species::Ball;
    Rgb c = ball ? palette::kBall : palette::kCoal;
    float shine = ball ? kShineBall : kShineCoal;
    if (speed) {
      c = speed_color(i < f.velocity_m_s.size() ? f.velocity_m_s[i].norm() / v_max : 0.0);
      shine = kShineSpeed;
    }
    std::vector<float>& dst = 2.0 * r * px_per_m + 1.0 > max_point_px ? quads : points;
    dst.insert(dst.end(), {float(x.y()), float(x.z()), float(x.x()), float(r)});
    push_color(dst, c);
    dst.push_back(shine);
  }
}

// Binds vertex array `vao` and its buffer `vbo` and uploads `data` into it (GL_STREAM_DRAW).
void upload(GLuint vao, GLuint vbo, const std::vector<float>& data) {
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(), GL_STREAM_DRAW);
}

// The picture from the context's RGBA pixels, bottom row first: RGB, top row first.
Image read_back(const std::uint8_t* src, int width, int height) {
  Image im;
  im.width = width;
  im.height = height;
  im.rgb.resize(std::size_t(width) * std::size_t(height) * 3);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = src + std::size_t(height - 1 - y) * std::size_t(width) * 4;
    std::uint8_t* dst = &im.rgb[std::size_t(y) * std::size_t(width) * 3];
    for (int x = 0; x < width; ++x) std::memcpy(dst + 3 * x, row + 4 * x, 3);
  }
  return im;
}

}  // namespace

struct FrameRenderer::Gl {
  GLuint flat_prog = 0, sphere_prog = 0;
  GLuint flat_vao = 0, flat_vbo = 0, point_vao = 0, point_vbo = 0, quad_vao = 0, quad_vbo = 0;
  float max_point_px = 1;  // largest point size the driver draws. px
};

FrameRenderer::FrameRenderer(int width_px, int height_px) : width_(width_px), height_(height_px) {
  if (width_px < 16 || height_px < 16 || width_px > 16384 || height_px > 16384)
    throw InputError("renderer: picture size " + std::to_string(width_px) + " x " + std::to_string(height_px) +
                     " px is not allowed; allowed: 16-16384 px each way");
  context_ = std::make_unique<GlContext>(width_px, height_px);
  gl_ = std::make_unique<Gl>();
  Gl& g = *gl_;
  g.flat_prog = link_program(kFlatVertex, kFlatFragment, "wall");
  g.sphere_prog = link_program(kSphereVertex, kSphereFragment, "sphere impostor");
  // Walls: per-vertex (y, z, x, r, g, b).
  glGenVertexArrays(1, &g.flat_vao);
  glGenBuffers(1, &g.flat_vbo);
  glBindVertexArray(g.flat_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.flat_vbo);
  float_attributes({3, 3}, kFlatFloats, 0);
  // Spheres drawn as points: per-vertex (y, z, x, radius, r, g, b, shine).
  glGenVertexArrays(1, &g.point_vao);
  glGenBuffers(1, &g.point_vbo);
  glBindVertexArray(g.point_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.point_vbo);
  float_attributes({3, 1, 3, 1}, kSphereFloats, 0);
  // Spheres too big for a point: the same data per instance of a 4-vertex strip.
  glGenVertexArrays(1, &g.quad_vao);
  glGenBuffers(1, &g.quad_vbo);
  glBindVertexArray(g.quad_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.quad_vbo);
  float_attributes({3, 1, 3, 1}, kSphereFloats, 1);
  glBindVertexArray(0);
  // Fixed state: depth test (later draws win ties), point size from the shader.
  float range[2] = {1, 1};
  glGetFloatv(GL_POINT_SIZE_RANGE, range);
  g.max_point_px = range[1];
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glDisable(GL_CULL_FACE);
  glDisable(GL_DITHER);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw RunError("renderer: OpenGL error " + std::to_string(e) + " while setting up (" + context_->description() + ")");
}

FrameRenderer::~FrameRenderer() = default;

const std::string& FrameRenderer::gl_description() const { return context_->description(); }

Image FrameRenderer::render(const Frame& f, const DrumGeometry& geom, const RenderOptions& opt) {
  context_->make_current();
  const ViewLayout L = make_view_layout(geom, width_, height_, opt);
  const std::size_t n = f.size();
  if (n && (!f.props || f.props->size() != n))
    throw RunError("renderer: frame of " + std::to_string(n) + " particles has properties for " + std::to_string(f.props ? f.props->size() : 0));
  const double depth_m = depth_range_m(f, geom);
  const double v_max = speed_top_m_s(f, opt);
  std::vector<float> points, quads;
  sphere_vertices(f, opt, v_max, L.px_per_m, gl_->max_point_px, points, quads);
  draw(L, depth_m, wall_vertices(geom, f.drum_angle_rad, depth_m, L.px_per_m), points, quads);
  Image im = read_back(context_->rgba(), width_, height_);
  // Annotations: caption, colour bar, species key, scale bar, rotation arrow (as the options ask).
  draw_annotations(im, L, opt, v_max);
  return im;
}

void FrameRenderer::draw(const ViewLayout& L, double depth_m, const std::vector<float>& walls, const std::vector<float>& points,
                         const std::vector<float>& quads) {
  Gl& g = *gl_;
  // Clear to the background and draw: walls, then points, then quads.
  glViewport(0, 0, width_, height_);
  glClearColor(palette::kBackground[0] / 255.0f, palette::kBackground[1] / 255.0f, palette::kBackground[2] / 255.0f, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const float sx = float(2.0 * L.px_per_m / width_), sy = float(2.0 * L.px_per_m / height_);
  const float ox = float(2.0 * L.axis_col / width_ - 1.0), oy = float(1.0 - 2.0 * L.axis_row / height_);
  const float dz = float(1.0 / depth_m);
  // Wall triangles.
  glUseProgram(g.flat_prog);
  glUniform2f(glGetUniformLocation(g.flat_prog, "u_scale"), sx, sy);
  glUniform2f(glGetUniformLocation(g.flat_prog, "u_offset"), ox, oy);
  glUniform1f(glGetUniformLocation(g.flat_prog, "u_depth"), dz);
  upload(g.flat_vao, g.flat_vbo, walls);
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(walls.size() / kFlatFloats));
  // Sphere impostors; light from the upper left, in front.
  const Eigen::Vector3d light = Eigen::Vector3d(-0.35, 0.55, 0.76).normalized();
  const Eigen::Vector3d half = (light + Eigen::Vector3d::UnitZ()).normalized();
  glUseProgram(g.sphere_prog);
  auto u = [&](const char* name) { return glGetUniformLocation(g.sphere_prog, name); };
  glUniform2f(u("u_scale"), sx, sy);
  glUniform2f(u("u_offset"), ox, oy);
  glUniform1f(u("u_depth"), dz);
  glUniform2f(u("u_viewport"), float(width_), float(height_));
  glUniform1f(u("u_px_per_m"), float(L.px_per_m));
  glUniform3f(u("u_light"), float(light.x()), float(light.y()), float(light.z()));
  glUniform3f(u("u_half"), float(half.x()), float(half.y()), float(half.z()));
  if (!points.empty()) {
    glUniform1i(u("u_quad"), 0);
    upload(g.point_vao, g.point_vbo, points);
    glDrawArrays(GL_POINTS, 0, GLsizei(points.size() / kSphereFloats));
  }
  if (!quads.empty()) {
    glUniform1i(u("u_quad"), 1);
    upload(g.quad_vao, g.quad_vbo, quads);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(quads.size() / kSphereFloats));
  }
  glBindVertexArray(0);
  glFinish();
  if (const GLenum e = glGetError(); e != GL_NO_ERROR) throw RunError("renderer: OpenGL error " + std::to_string(e) + " while drawing");
}

}  // namespace millsim::render
