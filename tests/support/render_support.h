// Shared by the renderer's tests: which OpenGL backend they draw with, the one renderer
// they draw with, and the thresholds of the golden comparison.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "kinema/image/image.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/oiio/image_oiio.h"
#include "kinema/render/gl_backend.h"
#include "kinema/render/renderer.h"
#include "kinema/render/scene.h"
#include "support/test_support.h"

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

// Classifies an RGBA pixel as one of the figure's three colours, by hue.
enum class Hue { other, blue, orange, grey };
inline Hue hue(const std::uint8_t* p) {
  const int r = p[0], g = p[1], b = p[2];
  if (b > r + 40 && b > g + 10) return Hue::blue;
  if (r > b + 60 && r > g + 20) return Hue::orange;
  if (std::max({r, g, b}) - std::min({r, g, b}) < 30 && r < 170) return Hue::grey;
  return Hue::other;
}

// The bounding box of the figure's left and right pixels (blue and orange: not the centre
// line, floor or grid) in a rendered frame.
struct Box {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  int count = 0;               // the blue and orange pixels
  int hues[4] = {0, 0, 0, 0};  // every pixel's Hue
  int width() const { return x1 - x0 + 1; }
  int height() const { return y1 - y0 + 1; }
  int of(Hue h) const { return hues[int(h)]; }
};

inline Box figure_box(const Pixels& p) {
  Box box;
  for (int y = 0; y < p.height; ++y) {
    for (int x = 0; x < p.width; ++x) {
      const Hue h = hue(p.rgba.data() + (std::size_t(y) * p.width + x) * 4);
      box.hues[int(h)]++;
      if (h == Hue::blue || h == Hue::orange) {
        ++box.count;
        box.x0 = std::min(box.x0, x), box.y0 = std::min(box.y0, y);
        box.x1 = std::max(box.x1, x), box.y1 = std::max(box.y1, y);
      }
    }
  }
  return box;
}

// Which pixels of the box (x0, y0, width, height) of `image` show a figure: those off the
// plain `background` by more than 60 levels (render without the ground to compare shapes).
inline std::vector<bool> figure_mask(const Image& image, int x0, int y0, int width, int height,
                                     const render::Color& background) {
  std::vector<bool> mask;
  const int bg[3] = {to_level(background.r), to_level(background.g), to_level(background.b)};
  for (int y = y0; y < y0 + height; ++y)
    for (int x = x0; x < x0 + width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      int off = 0;
      for (int c = 0; c < 3; ++c) off = std::max(off, std::abs(int(p[c]) - bg[c]));
      mask.push_back(off > 60);
    }
  return mask;
}

// The share of the figure's pixels (in either mask) where the two masks disagree; 1 when
// neither shows a figure (nothing drawn is no match).
inline double mask_mismatch(const std::vector<bool>& a, const std::vector<bool>& b) {
  int either = 0, differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    either += a[i] || b[i];
    differ += a[i] != b[i];
  }
  return either ? double(differ) / either : 1.0;
}

// The sample walk of data/, read once for the tests that need a real clip.
struct SampleClip {
  Skeleton skeleton = read_asf(sample_asf);
  Motion motion = read_amc(sample_amc, skeleton);
};
inline const SampleClip& sample_clip() {
  static const SampleClip clip;
  return clip;
}

}  // namespace kinema::test
