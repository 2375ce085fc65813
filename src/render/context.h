// An OpenGL 3.3 core-profile context with no window system: the one interface over the
// backends of kinema/render/gl_backend.h, each in a file of its own (context_egl.cpp,
// context_osmesa.cpp, compiled when CMake found the library). The renderer draws into
// framebuffer objects only, so a context needs no default framebuffer of any size.
//
// One backend per process: gl.h's function pointers are process-wide, and those loaded
// through OSMesaGetProcAddress (Mesa's own dispatch) do nothing under an EGL context
// (glvnd's dispatch), and the other way round. Any number of contexts of that backend.
#pragma once

#include <memory>
#include <string>

#include "kinema/render/gl_backend.h"

namespace kinema::render {

class GlContext {
 public:
  // Creates a context of `backend` (automatic: the first of built_gl_backends() that
  // works, or the one already in use in this process), makes it current on this thread
  // and loads gl.h's functions. Throws std::runtime_error saying why each backend tried
  // failed, or when another backend is in use in this process.
  static std::unique_ptr<GlContext> create(GlBackend backend);
  virtual ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  virtual void make_current() = 0;
  const GlInfo& info() const { return info_; }

 protected:
  GlContext() = default;
  // Loads gl.h's functions through `get_proc` and fills info() from the current context.
  void finish_setup(GlBackend backend, std::string platform, void* (*get_proc)(const char*));

 private:
  GlInfo info_;
};

// The backends, defined where they are built; each throws std::runtime_error saying why
// it cannot give a context.
std::unique_ptr<GlContext> make_egl_context(bool gpu);
std::unique_ptr<GlContext> make_osmesa_context();

}  // namespace kinema::render
