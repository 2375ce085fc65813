// --gl on every command that renders: which OpenGL backend (kinema/render/gl_backend.h).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "kinema/base/text.h"
#include "kinema/render/gl_backend.h"

namespace kinema::cli {

// The names this build has, for messages: "auto, egl, egl-gpu, osmesa".
inline std::string built_gl_backend_names() {
  std::string names = "auto";
  for (render::GlBackend b : render::built_gl_backends()) {
    names += ", " + std::string(render::gl_backend_name(b));
    if (b == render::GlBackend::egl) names += ", egl-gpu";
  }
  return names;
}

// A backend name this build has.
inline CLI::Validator gl_backend_name() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto backend = render::parse_gl_backend(text);
        if (!backend) {
          return quote(text) + " is not a backend; this kinema has " + built_gl_backend_names();
        }
        if (!render::gl_backend_built(*backend)) {
          return "this kinema was built without " + text + "; it has " + built_gl_backend_names();
        }
        return "";
      },
      "BACKEND");
}

inline render::GlBackend to_gl_backend(const std::string& text) {
  return render::parse_gl_backend(text).value_or(render::GlBackend::automatic);
}

inline void add_gl_option(CLI::App& command, std::string& backend) {
  command
      .add_option("--gl", backend,
                  "OpenGL backend: auto (the first that works of egl, osmesa), egl (surfaceless, "
                  "llvmpipe), osmesa (llvmpipe), egl-gpu (the first hardware EGL device: not "
                  "the golden images' pixels); 'kinema info --gl' shows what auto picks")
      ->check(gl_backend_name())
      ->envname("KINEMA_GL")
      ->capture_default_str();
}

}  // namespace kinema::cli
