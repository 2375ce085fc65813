#include "shader.h"

#include <stdexcept>
#include <string>

#include "gl.h"
#include "shader_sources.h"

namespace kinema::render {
namespace {

std::string shader_log(GLuint shader) {
  GLint length = 0;
  gl::GetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::string log(std::size_t(length > 0 ? length : 1), '\0');
  gl::GetShaderInfoLog(shader, GLsizei(log.size()), nullptr, log.data());
  return log.c_str();
}

std::string_view embedded_or_throw(std::string_view file_name) {
  const std::string_view source = embedded_shader(file_name);
  if (source.empty()) {
    throw std::runtime_error("shaders/" + std::string(file_name) + ": not embedded in the binary");
  }
  return source;
}

GLuint compile(GLenum stage, std::string_view file_name, std::string_view source) {
  const GLuint shader = gl::CreateShader(stage);
  const char* text = source.data();
  const GLint length = GLint(source.size());
  gl::ShaderSource(shader, 1, &text, &length);
  gl::CompileShader(shader);
  GLint ok = GL_FALSE;
  gl::GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    const std::string log = shader_log(shader);
    gl::DeleteShader(shader);
    throw std::runtime_error("shaders/" + std::string(file_name) + ": compile error:\n" + log);
  }
  return shader;
}

}  // namespace

ShaderProgram::ShaderProgram(std::string_view vertex_name, std::string_view fragment_name)
    : ShaderProgram(vertex_name, embedded_or_throw(vertex_name), fragment_name,
                    embedded_or_throw(fragment_name)) {}

ShaderProgram::ShaderProgram(std::string_view vertex_name, std::string_view vertex_source,
                             std::string_view fragment_name, std::string_view fragment_source)
    : name_("shaders/" + std::string(vertex_name) + " + shaders/" + std::string(fragment_name)) {
  const GLuint vertex = compile(GL_VERTEX_SHADER, vertex_name, vertex_source);
  GLuint fragment = 0;
  try {
    fragment = compile(GL_FRAGMENT_SHADER, fragment_name, fragment_source);
  } catch (...) {
    gl::DeleteShader(vertex);
    throw;
  }
  program_ = gl::CreateProgram();
  gl::AttachShader(program_, vertex);
  gl::AttachShader(program_, fragment);
  gl::LinkProgram(program_);
  // The program keeps the compiled stages; the shader objects are no longer needed.
  gl::DeleteShader(vertex);
  gl::DeleteShader(fragment);
  GLint ok = GL_FALSE;
  gl::GetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    gl::GetProgramiv(program_, GL_INFO_LOG_LENGTH, &length);
    std::string log(std::size_t(length > 0 ? length : 1), '\0');
    gl::GetProgramInfoLog(program_, GLsizei(log.size()), nullptr, log.data());
    gl::DeleteProgram(program_);
    throw std::runtime_error(name_ + ": link error:\n" + std::string(log.c_str()));
  }
}

ShaderProgram::~ShaderProgram() {
  if (program_) gl::DeleteProgram(program_);
}

void ShaderProgram::use() const { gl::UseProgram(program_); }

int ShaderProgram::uniform(const char* name) const {
  return gl::GetUniformLocation(program_, name);
}

}  // namespace kinema::render
