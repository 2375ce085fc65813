#include "context.h"

// gl.h (glcorearb.h) before osmesa.h (which pulls in the legacy GL/gl.h): in the other
// order glcorearb.h would skip the OpenGL 1.x declarations that gl.h already made.
#include "gl.h"
// clang-format off
#include <GL/osmesa.h>
// clang-format on

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "kinema/render/sequence.h"

namespace kinema::render {

struct GlContext::State {
  OSMesaContext context = nullptr;
  // OSMesa insists on a default framebuffer in client memory. Everything is drawn into
  // framebuffer objects, so a tiny one is enough.
  std::vector<std::uint8_t> default_buffer = std::vector<std::uint8_t>(4 * 4 * 4);
};

namespace {
void* proc_address(const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }
}  // namespace

GlContext::GlContext() : state_(std::make_unique<State>()) {
  // llvmpipe rasterises on LP_NUM_THREADS threads. Unset, Mesa 22 here rendered as slowly
  // as with 0 (about 14 against 19-25 frames/s for the CMU walk at 640x480, 2 cores). Its
  // tiles are binned and shaded the same way whatever the count, so the pixels do not
  // depend on it. A value the user set wins. The cores are the ones this process may use
  // (its CPU affinity: Slurm, taskset, a cgroup cpuset), not the machine's. They are
  // shared with render_sequence's encoder threads, one per core by default too: that split
  // was the fastest measured (bench/RESULTS.md, "End to end: the render pipeline").
  const int cores = usable_cpu_count();
  ::setenv("LP_NUM_THREADS", std::to_string(std::min(cores, 16)).c_str(), 0);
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
  state_->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!state_->context) {
    throw std::runtime_error("OSMesa could not create an OpenGL 3.3 core-profile context");
  }
  make_current();
  gl::load(&proc_address);
}

GlContext::~GlContext() {
  if (state_->context) OSMesaDestroyContext(state_->context);
}

void GlContext::make_current() {
  if (!OSMesaMakeCurrent(state_->context, state_->default_buffer.data(), GL_UNSIGNED_BYTE, 4, 4)) {
    throw std::runtime_error("OSMesaMakeCurrent failed");
  }
}

std::string GlContext::renderer_name() const {
  const auto* name = reinterpret_cast<const char*>(gl::GetString(GL_RENDERER));
  return name ? name : "unknown";
}

}  // namespace kinema::render
