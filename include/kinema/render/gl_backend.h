// Which OpenGL implementation the renderer draws with, and what it turned out to be.
//
// Two backends give llvmpipe (Mesa's software rasteriser) with no display and no GPU:
//   egl     EGL on EGL_MESA_platform_surfaceless: a context with no surface at all, drawing
//           into framebuffer objects. What remains once OSMesa is gone (Mesa 25.1 removed it).
//   osmesa  OSMesa, Mesa's off-screen library, as kinema has always used.
// On one machine the two give the same bytes for the same scene (tests/render/gl_backend_test.cpp):
// both are the same llvmpipe behind a different front door.
//
// A third draws on a GPU, when asked for by name and never by `auto`:
//   egl-gpu EGL_EXT_platform_device on the first device that is not Mesa's software device
//           (EGL_MESA_device_software): a GPU server's driver (NVIDIA's, or Mesa's radeonsi,
//           iris, ...), still with no display. Its pixels are not llvmpipe's, so the golden
//           images do not hold for it.
//
// `auto` tries egl, then osmesa: the first that gives an OpenGL 3.3 core context.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace kinema::render {

enum class GlBackend { automatic, egl, egl_gpu, osmesa };

// "auto", "egl", "egl-gpu", "osmesa".
std::string_view gl_backend_name(GlBackend backend);
// The backend a name gives; nullopt for any other text.
std::optional<GlBackend> parse_gl_backend(std::string_view name);
// The backends this build has (CMake's KINEMA_WITH_EGL, KINEMA_WITH_OSMESA), in the order
// `auto` tries them; egl stands for egl-gpu too.
std::vector<GlBackend> built_gl_backends();
// Whether this build has `backend` (automatic: always).
bool gl_backend_built(GlBackend backend);

// What a renderer's context is.
struct GlInfo {
  GlBackend backend = GlBackend::automatic;  // the one chosen, never automatic
  std::string platform;                      // e.g. "EGL_MESA_platform_surfaceless"
  std::string renderer;                      // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version;                       // GL_VERSION, e.g. "4.5 (Core Profile) Mesa 22.3.6"
  std::string mesa_version;                  // "22.3.6" from GL_VERSION; "" when not Mesa

  // One line for messages: "egl (EGL_MESA_platform_surfaceless), llvmpipe (...), Mesa 22.3.6".
  std::string summary() const;
};

}  // namespace kinema::render
