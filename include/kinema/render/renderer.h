// The frame renderer: one offscreen OpenGL 3.3 context (EGL or OSMesa, llvmpipe: see
// gl_backend.h) with its shaders and meshes made once, then any number of Scenes rendered
// to pixels.
//
// Each render draws at one sample per pixel into an sRGB framebuffer (lighting in linear
// light, encoded to sRGB once by the framebuffer) and reads it back. Edges are smooth all
// the same: the shaders compute how much of each pixel a capsule or a grid line covers
// (see src/render/renderer.cpp). Figures are instanced draws of one box, in which each
// capsule is ray-cast; nothing is compiled or built per frame, and the per-instance
// buffers are rewritten in place.
#pragma once

#include <memory>
#include <string>

#include "kinema/image/image.h"
#include "kinema/render/gl_backend.h"
#include "kinema/render/scene.h"

namespace kinema::render {

class Renderer {
 public:
  // Creates the context, compiles shaders/, builds the meshes. Throws std::runtime_error
  // when no context of `backend` can be made or the shaders fail (the message names the
  // shader file and the log). One backend per process (src/render/context.h).
  explicit Renderer(GlBackend backend = GlBackend::automatic);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders `scene` into `out` (resized as needed): top row first, straight alpha.
  void render(const Scene& scene, Pixels& out);
  Pixels render(const Scene& scene);

  std::string gl_renderer() const;  // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  const GlInfo& gl_info() const;    // the backend chosen, GL_RENDERER, GL_VERSION, Mesa's
  int samples() const;              // samples per pixel: 1 (edges are anti-aliased in the shaders)

  static constexpr int max_size = 16384;  // the largest width or height accepted

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kinema::render
