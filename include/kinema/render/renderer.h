// The frame renderer: one offscreen OpenGL 3.3 context (OSMesa, llvmpipe) with its
// shaders and meshes made once, then any number of Scenes rendered to pixels.
//
// Each render draws into a 4x multisampled sRGB framebuffer (lighting in linear light,
// encoded to sRGB once by the framebuffer), resolves it into a single-sampled one and
// reads it back. (Above about 11585x11585 llvmpipe cannot hold a 4x target; such frames
// are drawn single-sampled, see src/render/framebuffer.cpp.) Figures are instanced draws of one capsule mesh; nothing is compiled or
// built per frame except the small per-instance buffers.
#pragma once

#include <memory>
#include <string>

#include "kinema/image.h"
#include "kinema/render/scene.h"

namespace kinema::render {

class Renderer {
 public:
  // Creates the context, compiles shaders/, builds the meshes. Throws std::runtime_error
  // when OSMesa or the shaders fail (the message names the shader file and the log).
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders `scene` into `out` (resized as needed): top row first, straight alpha.
  void render(const Scene& scene, Pixels& out);
  Pixels render(const Scene& scene);

  std::string gl_renderer() const;  // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  int samples() const;              // MSAA samples per pixel in use

  static constexpr int max_size = 16384;  // the largest width or height accepted

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kinema::render
