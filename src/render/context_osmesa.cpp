// The OSMesa backend: Mesa's off-screen library, llvmpipe behind it. Mesa 25.1 removed it;
// context_egl.cpp is the backend that remains.

// gl.h (glcorearb.h) before osmesa.h (which pulls in the legacy GL/gl.h): in the other
// order glcorearb.h would skip the OpenGL 1.x declarations that gl.h already made.
#include "gl.h"
// clang-format off
#include <GL/osmesa.h>
// clang-format on

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "context.h"

namespace kinema::render {
namespace {

void* proc_address(const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext() {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              0,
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
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!context_) {
      throw std::runtime_error("OSMesa could not create an OpenGL 3.3 core-profile context");
    }
    try {
      make_current();
      finish_setup(GlBackend::osmesa, "OSMesa", &proc_address);
    } catch (...) {
      OSMesaDestroyContext(context_);
      throw;
    }
  }
  ~OsmesaContext() override { OSMesaDestroyContext(context_); }

  void make_current() override {
    if (!OSMesaMakeCurrent(context_, default_buffer_.data(), GL_UNSIGNED_BYTE, 4, 4)) {
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
  }

 private:
  OSMesaContext context_ = nullptr;
  // OSMesa insists on a default framebuffer in client memory. Everything is drawn into
  // framebuffer objects, so a tiny one is enough.
  std::vector<std::uint8_t> default_buffer_ = std::vector<std::uint8_t>(4 * 4 * 4);
};

}  // namespace

std::unique_ptr<GlContext> make_osmesa_context() { return std::make_unique<OsmesaContext>(); }

}  // namespace kinema::render
