#include "context.h"

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>

#include "gl.h"
#include "kinema/base/cpu.h"

namespace kinema::render {

std::string GlInfo::summary() const {
  std::string text = std::string(gl_backend_name(backend)) + " (" + platform + "), " + renderer;
  text += mesa_version.empty() ? ", " + version : ", Mesa " + mesa_version;
  return text;
}

namespace {

// The backends whose gl.h pointers work together: EGL's come from glvnd's dispatch for
// either platform, OSMesa's from Mesa's own.
bool same_dispatch(GlBackend a, GlBackend b) {
  return (a == GlBackend::osmesa) == (b == GlBackend::osmesa);
}

std::mutex contexts_mutex;
int live_contexts = 0;                          // under contexts_mutex
GlBackend live_backend = GlBackend::automatic;  // of the live contexts

std::unique_ptr<GlContext> make(GlBackend backend) {
  switch (backend) {
    case GlBackend::egl:
    case GlBackend::egl_gpu:
#ifdef KINEMA_WITH_EGL
      return make_egl_context(backend == GlBackend::egl_gpu);
#else
      throw std::runtime_error("this kinema was built without EGL (KINEMA_WITH_EGL)");
#endif
    case GlBackend::osmesa:
#ifdef KINEMA_WITH_OSMESA
      return make_osmesa_context();
#else
      throw std::runtime_error("this kinema was built without OSMesa (KINEMA_WITH_OSMESA)");
#endif
    case GlBackend::automatic:
      break;
  }
  throw std::logic_error("no backend to make");
}

}  // namespace

std::unique_ptr<GlContext> GlContext::create(GlBackend backend) {
  // llvmpipe rasterises on LP_NUM_THREADS threads, read when its screen is made (OSMesa's
  // first context, EGL's eglInitialize). One more than the cores: on 2 cores 3 threads drew
  // the walk 1.05x faster than 2 at 640x480 and at 1280x720, and 4 no faster than 3; on 1
  // core 0, 1 and 2 were the same (bench/RESULTS.md, "llvmpipe rasteriser threads"). Its tiles
  // are binned and shaded the same way whatever the count, so the pixels do not depend on
  // it (docs/regression-testing.md measures it). A value the user set wins. The cores are
  // the ones this process may use (its CPU affinity: Slurm, taskset, a cgroup cpuset), not
  // the machine's. They are shared with render_sequence's encoder threads, one per core by
  // default (bench/RESULTS.md, "Encoder threads").
  const int cores = usable_cpu_count();
  ::setenv("LP_NUM_THREADS", std::to_string(std::min(cores + 1, 16)).c_str(), 0);

  const std::lock_guard<std::mutex> lock(contexts_mutex);
  if (live_contexts > 0) {
    if (backend == GlBackend::automatic) backend = live_backend;
    if (!same_dispatch(backend, live_backend)) {
      throw std::runtime_error("cannot make an " + std::string(gl_backend_name(backend)) +
                               " context while " + std::string(gl_backend_name(live_backend)) +
                               " ones exist: one OpenGL backend per process");
    }
  }
  std::unique_ptr<GlContext> context;
  if (backend != GlBackend::automatic) {
    context = make(backend);
  } else {
    std::string why;
    for (GlBackend candidate : built_gl_backends()) {
      try {
        context = make(candidate);
        break;
      } catch (const std::runtime_error& e) {
        why += std::string(why.empty() ? "" : "; ") + std::string(gl_backend_name(candidate)) +
               ": " + e.what();
      }
    }
    if (!context) throw std::runtime_error("no OpenGL backend works: " + why);
  }
  ++live_contexts;
  live_backend = context->info().backend;
  return context;
}

GlContext::~GlContext() {
  if (info_.backend == GlBackend::automatic) return;  // never finished: never counted
  const std::lock_guard<std::mutex> lock(contexts_mutex);
  --live_contexts;
}

void GlContext::finish_setup(GlBackend backend, std::string platform,
                             void* (*get_proc)(const char*)) {
  gl::load(get_proc);
  const auto text = [](GLenum name) {
    const auto* value = reinterpret_cast<const char*>(gl::GetString(name));
    return std::string(value ? value : "unknown");
  };
  info_.renderer = text(GL_RENDERER);
  info_.version = text(GL_VERSION);
  info_.platform = std::move(platform);
  const std::size_t mesa = info_.version.find("Mesa ");
  if (mesa != std::string::npos) {
    const std::size_t start = mesa + 5;
    info_.mesa_version = info_.version.substr(start, info_.version.find(' ', start) - start);
  }
  info_.backend = backend;
}

}  // namespace kinema::render
