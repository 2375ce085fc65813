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

void check_complete(const char* which) {
  const GLenum status = gl::CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error(std::string(which) + " framebuffer incomplete: status " +
                             std::to_string(status));
  }
}
}  // namespace

void Framebuffers::begin(int width, int height) {
  if (width != width_ || height != height_) {
    release();
    // sRGB colour: shaders write linear light and the store encodes it, once.
    color_ms_ = make_renderbuffer(samples_, GL_SRGB8_ALPHA8, width, height);
    depth_ms_ = make_renderbuffer(samples_, GL_DEPTH_COMPONENT24, width, height);
    color_resolved_ = make_renderbuffer(0, GL_SRGB8_ALPHA8, width, height);

    gl::GenFramebuffers(1, &multisampled_);
    gl::BindFramebuffer(GL_FRAMEBUFFER, multisampled_);
    gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_ms_);
    gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_ms_);
    check_complete("multisampled");

    gl::GenFramebuffers(1, &resolved_);
    gl::BindFramebuffer(GL_FRAMEBUFFER, resolved_);
    gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                color_resolved_);
    check_complete("resolve");
    gl::check("creating framebuffers");
    width_ = width;
    height_ = height;
  }
  gl::BindFramebuffer(GL_FRAMEBUFFER, multisampled_);
  gl::Viewport(0, 0, width, height);
}

void Framebuffers::resolve_and_read(std::vector<std::uint8_t>& rgba_bottom_up) {
  gl::BindFramebuffer(GL_READ_FRAMEBUFFER, multisampled_);
  gl::BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolved_);
  gl::BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
  gl::BindFramebuffer(GL_READ_FRAMEBUFFER, resolved_);
  rgba_bottom_up.resize(std::size_t(width_) * height_ * 4);
  gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
  // Read the stored (sRGB-encoded) bytes as they are.
  gl::ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba_bottom_up.data());
  gl::check("reading pixels");
}

}  // namespace kinema::render
