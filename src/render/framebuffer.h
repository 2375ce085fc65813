// The offscreen framebuffers: a multisampled sRGB colour + depth target to draw into, and
// a single-sampled sRGB target it is resolved into before read-back (glReadPixels cannot
// read a multisampled buffer).
//
// When the driver cannot make the multisampled target at a size, the frame is drawn
// single-sampled instead (see begin()).
#pragma once

#include <cstdint>
#include <vector>

namespace kinema::render {

class Framebuffers {
 public:
  explicit Framebuffers(int samples) : wanted_samples_(samples), samples_(samples) {}
  ~Framebuffers();
  Framebuffers(const Framebuffers&) = delete;
  Framebuffers& operator=(const Framebuffers&) = delete;

  // (Re)creates the targets when the size changes; binds the one to draw into.
  void begin(int width, int height);
  // Resolves and reads back: RGBA8 rows, bottom row first (OpenGL's order).
  void resolve_and_read(std::vector<std::uint8_t>& rgba_bottom_up);

  // Samples per pixel of the current target: 1 when it is not multisampled.
  int samples() const { return samples_ > 1 ? samples_ : 1; }

 private:
  bool create(int samples, int width, int height);
  void release();
  int wanted_samples_, samples_;
  int width_ = 0, height_ = 0;
  unsigned multisampled_ = 0, resolved_ = 0;
  unsigned color_ms_ = 0, depth_ms_ = 0, color_resolved_ = 0;
};

}  // namespace kinema::render
