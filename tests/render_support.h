// Shared by the renderer's tests: which OpenGL backend they draw with, the one renderer
// they draw with, and the thresholds of the golden comparison.
#pragma once

#include <cstdlib>

#include "kinema/image.h"
#include "kinema/render/gl_backend.h"
#include "kinema/render/renderer.h"

namespace kinema::test {

// The backend named by the environment variable KINEMA_GL (as `kinema --gl` reads it), or
// auto. tests/CMakeLists.txt runs the render and golden tests once per backend built.
inline render::GlBackend gl_backend() {
  const char* name = std::getenv("KINEMA_GL");
  return render::parse_gl_backend(name ? name : "auto").value_or(render::GlBackend::automatic);
}

// One renderer, on gl_backend(), for the whole test program, as the CLI has one.
inline render::Renderer& renderer() {
  static render::Renderer instance(gl_backend());
  return instance;
}

// A channel fails when it is off by more than 0.02 (5 of 255); the image fails when more
// than 0.05% of its pixels do (153 pixels at 640x480, 38 at 320x240). Turning a forearm by
// 2° changes several times as many (golden_test.cpp, Perturbation); llvmpipe at SSE width
// or on any thread count moves none (docs/regression-testing.md).
inline CompareThresholds golden_thresholds() {
  CompareThresholds t;
  t.fail = 0.02;
  t.fail_percent = 0.05;
  return t;
}

}  // namespace kinema::test
