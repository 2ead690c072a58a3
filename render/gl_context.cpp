#include "render/gl_context.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>

#include <cstdlib>
#include <string_view>

#include "util/error.h"

namespace millsim::render {

GlContext::GlContext(int width, int height) : width_(width), height_(height) {
  // Mesa 22's OSMesa crashes (instead of returning null) when GALLIUM_DRIVER names a driver it lacks.
  if (const char* d = std::getenv("GALLIUM_DRIVER"); d && std::string_view(d) != "llvmpipe" && std::string_view(d) != "softpipe")
    throw RunError(std::string("renderer: GALLIUM_DRIVER=") + d +
                   " is not a driver OSMesa can draw off-screen with; allowed: llvmpipe, softpipe, or unset");
  // A core-profile 3.3 context with depth and no stencil or accumulation buffer.
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx)
    throw RunError(
        "renderer: OSMesaCreateContextAttribs failed to create an OpenGL 3.3 core off-screen context (Mesa's "
        "libOSMesa with the llvmpipe driver is needed; check that libosmesa6 is installed and GALLIUM_DRIVER, "
        "if set, names a software driver)");
  ctx_ = ctx;
  buffer_.assign(std::size_t(width) * std::size_t(height) * 4, 0);
  try {
    make_current();
  } catch (...) {
    OSMesaDestroyContext(ctx);
    throw;
  }
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  description_ = std::string(version ? version : "?") + " | " + (renderer ? renderer : "?");
}

GlContext::~GlContext() {
  if (ctx_) OSMesaDestroyContext(static_cast<OSMesaContext>(ctx_));
}

void GlContext::make_current() {
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(ctx_), buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw RunError("renderer: OSMesaMakeCurrent failed for a " + std::to_string(width_) + " x " + std::to_string(height_) +
                   " px buffer (the largest OSMesa allows is 16384 x 16384)");
}

}  // namespace millsim::render
