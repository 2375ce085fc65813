#include "framebuffer.h"

#include <stdexcept>
#include <string>

#include "gl.h"

namespace kinema::render {

Framebuffers::~Framebuffers() { release(); }

void Framebuffers::release() {
  if (framebuffer_) gl::DeleteFramebuffers(1, &framebuffer_);
  for (GLuint buffer : {color_, depth_stencil_}) {
    if (buffer) gl::DeleteRenderbuffers(1, &buffer);
  }
  framebuffer_ = color_ = depth_stencil_ = 0;
  width_ = height_ = 0;
}

namespace {
GLuint make_renderbuffer(GLenum format, int width, int height) {
  GLuint buffer = 0;
  gl::GenRenderbuffers(1, &buffer);
  gl::BindRenderbuffer(GL_RENDERBUFFER, buffer);
  gl::RenderbufferStorage(GL_RENDERBUFFER, format, width, height);
  return buffer;
}
}  // namespace

void Framebuffers::create(int width, int height) {
  release();
  // sRGB colour: shaders write linear light and the store encodes it, once. The stencil
  // lets a ghost's edges be blended once per pixel (renderer.cpp). At the largest size,
  // 16384x16384, each buffer is 1 GiB, within llvmpipe's 2 GiB limit per resource.
  color_ = make_renderbuffer(GL_SRGB8_ALPHA8, width, height);
  depth_stencil_ = make_renderbuffer(GL_DEPTH24_STENCIL8, width, height);
  gl::GenFramebuffers(1, &framebuffer_);
  gl::BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                              depth_stencil_);
  const GLenum status = gl::CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    release();
    throw std::runtime_error("cannot create a " + std::to_string(width) + "x" +
                             std::to_string(height) + " framebuffer: status " +
                             std::to_string(status));
  }
  gl::check("creating framebuffers");
  width_ = width;
  height_ = height;
}

void Framebuffers::begin(int width, int height) {
  if (width != width_ || height != height_) create(width, height);
  gl::BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  gl::Viewport(0, 0, width, height);
}

void Framebuffers::read(std::vector<std::uint8_t>& rgba) {
  rgba.resize(std::size_t(width_) * height_ * 4);
  gl::BindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_);
  gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
  // Read the stored (sRGB-encoded) bytes as they are.
  gl::ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  gl::check("reading pixels");
}

}  // namespace kinema::render
