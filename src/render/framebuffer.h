// The offscreen framebuffer: one single-sampled sRGB colour target with depth and stencil,
// drawn into and read back in place. Edges are anti-aliased in the shaders instead of by
// multisampling (see renderer.cpp), so there is nothing to resolve.
#pragma once

#include <cstdint>
#include <vector>

namespace kinema::render {

class Framebuffers {
 public:
  Framebuffers() = default;
  ~Framebuffers();
  Framebuffers(const Framebuffers&) = delete;
  Framebuffers& operator=(const Framebuffers&) = delete;

  // (Re)creates the target when the size changes and binds it.
  void begin(int width, int height);
  // RGBA8 rows in OpenGL's order (the row at y = 0 first) into `rgba`, resized as needed.
  void read(std::vector<std::uint8_t>& rgba);

 private:
  void create(int width, int height);
  void release();
  int width_ = 0, height_ = 0;
  unsigned framebuffer_ = 0, color_ = 0, depth_stencil_ = 0;
};

}  // namespace kinema::render
