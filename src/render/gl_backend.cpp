#include "kinema/render/gl_backend.h"

#include <algorithm>

namespace kinema::render {

std::string_view gl_backend_name(GlBackend backend) {
  switch (backend) {
    case GlBackend::automatic:
      return "auto";
    case GlBackend::egl:
      return "egl";
    case GlBackend::egl_gpu:
      return "egl-gpu";
    case GlBackend::osmesa:
      return "osmesa";
  }
  return "?";
}

std::optional<GlBackend> parse_gl_backend(std::string_view name) {
  for (GlBackend b :
       {GlBackend::automatic, GlBackend::egl, GlBackend::egl_gpu, GlBackend::osmesa}) {
    if (name == gl_backend_name(b)) return b;
  }
  return std::nullopt;
}

std::vector<GlBackend> built_gl_backends() {
  std::vector<GlBackend> built;
#ifdef KINEMA_WITH_EGL
  built.push_back(GlBackend::egl);
#endif
#ifdef KINEMA_WITH_OSMESA
  built.push_back(GlBackend::osmesa);
#endif
  return built;
}

bool gl_backend_built(GlBackend backend) {
  if (backend == GlBackend::automatic) return true;
  if (backend == GlBackend::egl_gpu) backend = GlBackend::egl;
  const std::vector<GlBackend> built = built_gl_backends();
  return std::find(built.begin(), built.end(), backend) != built.end();
}

}  // namespace kinema::render
