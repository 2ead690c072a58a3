// FrameRenderer: draws one frame of the charge as the cross-section seen along the mill axis (the
// paper's Fig. 5): the shell's staves as a ring, the lifter bars at the frame's drum angle, and every
// particle as a lit sphere with correct occlusion. Off-screen through OSMesa (GL 3.3 core): spheres are
// GL_POINTS impostors with a per-pixel normal and depth (gl_FragDepth); walls are triangles. The caption,
// colour bar, species key, scale bar and rotation arrow are drawn into the picture afterwards
// (render/annotations.h).
// Knows frames and the drum's geometry only, never an engine. Deterministic: the same frame, geometry and
// options give the same bytes. A renderer is used by one thread at a time (render() makes its context
// current on the calling thread).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/drum_geometry.h"
#include "engine/frame.h"
#include "render/image.h"
#include "render/render_options.h"

namespace millsim::render {

class GlContext;
struct ViewLayout;

class FrameRenderer {
 public:
  /// An off-screen renderer of width x height px pictures. Throws InputError for a size outside
  /// 16-16384 px and RunError naming what failed when the OSMesa context or the shaders cannot be made.
  FrameRenderer(int width_px, int height_px);
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  /// Renders a frame (positions, velocities for speed colouring, drum angle; radius and species from
  /// frame.props) in the drum `geometry`. Layout as make_view_layout(geometry, width, height, options).
  Image render(const Frame& frame, const DrumGeometry& geometry, const RenderOptions& options);

  int width() const { return width_; }    ///< px
  int height() const { return height_; }  ///< px
  /// The GL version and renderer string of the context ("4.5 (Core Profile) Mesa 22.3.6 | llvmpipe ...").
  const std::string& gl_description() const;

 private:
  struct Gl;  // GL object names (programs, buffers, vertex arrays)
  /// Clears to the background and draws the wall triangles, then the sphere points, then the sphere quads
  /// (vertices as the buffers hold them), `depth_m` the half-depth of the scene along x. m
  void draw(const ViewLayout& layout, double depth_m, const std::vector<float>& walls, const std::vector<float>& points,
            const std::vector<float>& quads);
  int width_, height_;
  std::unique_ptr<GlContext> context_;
  std::unique_ptr<Gl> gl_;
};

}  // namespace millsim::render
