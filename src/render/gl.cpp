#include "gl.h"

#include <cstdio>
#include <stdexcept>
#include <string>

namespace kinema::render::gl {

void load(void* (*get_proc)(const char* name)) {
#define KINEMA_GL_LOAD(type, name)                     \
  name = reinterpret_cast<type>(get_proc("gl" #name)); \
  if (!name) throw std::runtime_error("OpenGL function gl" #name " is not available");
  KINEMA_GL_FUNCTIONS(KINEMA_GL_LOAD)
#undef KINEMA_GL_LOAD
}

void check(const char* what) {
  const GLenum error = GetError();
  if (error != GL_NO_ERROR) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04x", error);
    throw std::runtime_error(std::string(what) + ": OpenGL error " + code);
  }
}

}  // namespace kinema::render::gl
