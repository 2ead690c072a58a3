// GlContext: an off-screen OpenGL 3.3 core context (OSMesa, Mesa's llvmpipe) with its own RGBA colour
// buffer and a 24-bit depth buffer. GL functions link directly from libOSMesa; no window, no display.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace millsim::render {

class GlContext {
 public:
  /// Creates the context and its buffer of width x height px. Throws RunError naming what failed
  /// (context creation, making it current, a GL version below 3.3).
  GlContext(int width, int height);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Makes this context current on the calling thread with its buffer (call before any GL work).
  void make_current();
  /// The colour buffer as OSMesa fills it: RGBA8, row 0 at the bottom. Valid after glFinish().
  const std::uint8_t* rgba() const { return buffer_.data(); }
  int width() const { return width_; }    ///< px
  int height() const { return height_; }  ///< px
  /// "GL_VERSION | GL_RENDERER", for reports.
  const std::string& description() const { return description_; }

 private:
  void* ctx_ = nullptr;  // OSMesaContext
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> buffer_;
  std::string description_;
};

}  // namespace millsim::render
