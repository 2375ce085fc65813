// An OpenGL 3.3 core-profile context from OSMesa (Mesa's llvmpipe rasterizer in
// software): no window system, no X, no EGL device, so it works with DISPLAY unset.
#pragma once

#include <memory>
#include <string>

namespace kinema::render {

class GlContext {
 public:
  // Creates the context, makes it current on this thread and loads gl.h's functions.
  // Throws std::runtime_error when OSMesa cannot give a 3.3 core context.
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  void make_current();
  std::string renderer_name() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace kinema::render
