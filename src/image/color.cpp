#include "kinema/image/color.h"

#include <algorithm>
#include <cmath>

namespace kinema {

double srgb_to_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

namespace {
// C is clamped by at most this much where alpha is not raised (see apply).
constexpr double tolerance = 0.25 / 255.0;
}  // namespace

void straighten_alpha(std::span<std::uint8_t> opaque_rgba, std::span<const std::uint8_t> coverage,
                      const Rgb& behind) {
  std::uint8_t* p = opaque_rgba.data();
  for (std::size_t i = 0; i + 3 < opaque_rgba.size() && i + 3 < coverage.size(); i += 4) {
    const int alpha = coverage[i + 3];
    // The straight colour C with a·C + (1 − a)·B = O, the opaque render's pixel. Where the
    // figure's highlights blend brighter than any straight colour in 0..1 can (they
    // saturate in linear light, which encoded compositing cannot follow), alpha is raised
    // just enough for C to stay in range: exact over the background, nearly so over others.
    double opaque[3];
    double needed = 0.0;
    for (int c = 0; c < 3; ++c) {
      opaque[c] = p[i + c] / 255.0;
      const double over = opaque[c] - behind[c] - tolerance;
      const double under = behind[c] - opaque[c] - tolerance;
      if (over > 0) needed = std::max(needed, over / (1.0 - behind[c]));
      if (under > 0) needed = std::max(needed, under / behind[c]);
    }
    const int stored = std::min(255, std::max(alpha, int(std::ceil(needed * 255.0 - 1e-9))));
    p[i + 3] = std::uint8_t(stored);
    if (stored == 255) continue;
    const double a = stored / 255.0;
    for (int c = 0; c < 3; ++c) {
      const double straight =
          stored == 0 ? 0.0 : std::clamp((opaque[c] - (1.0 - a) * behind[c]) / a, 0.0, 1.0);
      p[i + c] = std::uint8_t(std::lround(straight * 255.0));
    }
  }
}

void straight_to_premultiplied_linear(std::span<const std::uint8_t> rgba, const Rgb& background,
                                      std::span<float> out) {
  const Rgb behind_linear{srgb_to_linear(background[0]), srgb_to_linear(background[1]),
                          srgb_to_linear(background[2])};
  for (std::size_t i = 0; i + 3 < rgba.size() && i + 3 < out.size(); i += 4) {
    const double a = rgba[i + 3] / 255.0;
    for (int channel = 0; channel < 3; ++channel) {
      const double opaque = a * (rgba[i + channel] / 255.0) + (1.0 - a) * background[channel];
      const double value = srgb_to_linear(opaque) - (1.0 - a) * behind_linear[channel];
      out[i + channel] = float(std::max(value, 0.0));
    }
    out[i + 3] = float(a);
  }
}

}  // namespace kinema
