// A linked GLSL program built from two embedded shaders/ files.
#pragma once

#include <string>
#include <string_view>

namespace kinema::render {

class ShaderProgram {
 public:
  // Compiles shaders/<vertex_name> and shaders/<fragment_name> and links them. Errors
  // throw std::runtime_error with the shader's file name and the driver's log.
  ShaderProgram(std::string_view vertex_name, std::string_view fragment_name);
  // The same from given sources; the names are only for messages.
  ShaderProgram(std::string_view vertex_name, std::string_view vertex_source,
                std::string_view fragment_name, std::string_view fragment_source);
  ~ShaderProgram();
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  void use() const;
  // -1 when the uniform does not exist or was optimised away (GL then ignores it).
  int uniform(const char* name) const;

 private:
  unsigned program_ = 0;
  std::string name_;  // "figure.vert.glsl + figure.frag.glsl", for messages
};

}  // namespace kinema::render
