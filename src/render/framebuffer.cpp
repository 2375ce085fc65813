#include "framebuffer.h"

#include <stdexcept>
#include <string>

#include "gl.h"

namespace kinema::render {

Framebuffers::~Framebuffers() { release(); }

void Framebuffers::release() {
  if (multisampled_) gl::DeleteFramebuffers(1, &multisampled_);
  if (resolved_) gl::DeleteFramebuffers(1, &resolved_);
  const GLuint buffers[] = {color_ms_, depth_ms_, color_resolved_};
  for (GLuint buffer : buffers) {
    if (buffer) gl::DeleteRenderbuffers(1, &buffer);
  }
  multisampled_ = resolved_ = color_ms_ = depth_ms_ = color_resolved_ = 0;
  width_ = height_ = 0;
}

namespace {
GLuint make_renderbuffer(int samples, GLenum format, int width, int height) {
  GLuint buffer = 0;
  gl::GenRenderbuffers(1, &buffer);
  gl::BindRenderbuffer(GL_RENDERBUFFER, buffer);
  gl::RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height);
  return buffer;
}

GLenum framebuffer_status() { return gl::CheckFramebufferStatus(GL_FRAMEBUFFER); }
}  // namespace

// Makes the draw target with `samples` (0: single-sampled, drawn and read in place) and,
// when multisampled, the target it resolves into. False when the draw target is incomplete.
bool Framebuffers::create(int samples, int width, int height) {
  release();
  // sRGB colour: shaders write linear light and the store encodes it, once.
  color_ms_ = make_renderbuffer(samples, GL_SRGB8_ALPHA8, width, height);
  depth_ms_ = make_renderbuffer(samples, GL_DEPTH_COMPONENT24, width, height);
  gl::GenFramebuffers(1, &multisampled_);
  gl::BindFramebuffer(GL_FRAMEBUFFER, multisampled_);
  gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_ms_);
  gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_ms_);
  if (framebuffer_status() != GL_FRAMEBUFFER_COMPLETE) {
    release();
    // Another driver may say GL_OUT_OF_MEMORY instead; dealt with here, so not an error.
    while (gl::GetError() != GL_NO_ERROR) {
    }
    return false;
  }
  if (samples > 0) {
    color_resolved_ = make_renderbuffer(0, GL_SRGB8_ALPHA8, width, height);
    gl::GenFramebuffers(1, &resolved_);
    gl::BindFramebuffer(GL_FRAMEBUFFER, resolved_);
    gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                color_resolved_);
    const GLenum status = framebuffer_status();
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("resolve framebuffer incomplete: status " + std::to_string(status));
    }
  }
  gl::check("creating framebuffers");
  samples_ = samples;
  width_ = width;
  height_ = height;
  return true;
}

void Framebuffers::begin(int width, int height) {
  if (width != width_ || height != height_) {
    // llvmpipe (Mesa 22) refuses a resource over 2 GiB, samples included, and says nothing:
    // the renderbuffer is left empty and the framebuffer incomplete. 4x sRGB colour is 16
    // bytes a pixel, over 2 GiB beyond about 11585x11585 (4 GiB at 16384x16384), while
    // single-sampled it stays within 1 GiB. So such frames are drawn without multisampling:
    // their edges alias, where a pixel is tiny, rather than the render failing.
    if (!create(wanted_samples_, width, height) && !create(0, width, height)) {
      throw std::runtime_error("cannot create a " + std::to_string(width) + "x" +
                               std::to_string(height) + " framebuffer, even single-sampled");
    }
  }
  gl::BindFramebuffer(GL_FRAMEBUFFER, multisampled_);
  gl::Viewport(0, 0, width, height);
}

void Framebuffers::resolve_and_read(std::vector<std::uint8_t>& rgba_bottom_up) {
  if (resolved_) {
    gl::BindFramebuffer(GL_READ_FRAMEBUFFER, multisampled_);
    gl::BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolved_);
    gl::BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                        GL_NEAREST);
  }
  // Single-sampled, the draw target is read as it is: a copy of up to 1 GiB saved.
  gl::BindFramebuffer(GL_READ_FRAMEBUFFER, resolved_ ? resolved_ : multisampled_);
  rgba_bottom_up.resize(std::size_t(width_) * height_ * 4);
  gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
  // Read the stored (sRGB-encoded) bytes as they are.
  gl::ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba_bottom_up.data());
  gl::check("reading pixels");
}

}  // namespace kinema::render
