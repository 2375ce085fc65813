// Colour spaces: the one place that says which space each buffer holds, and converts.
//
//   `#rrggbb` colours (render::Color)     sRGB-encoded, 0..1
//   shading and blending in the renderer  linear light: the framebuffer is sRGB, so the GPU
//                                         decodes, blends in linear light and encodes once
//   an opaque frame (Pixels)              sRGB-encoded 8-bit, alpha 255
//   a transparent frame (Pixels),         straight alpha, sRGB-encoded 8-bit, the colour
//     PNG and TIFF files                  chosen so that compositing over the background
//                                         colour in encoded values (as Pillow, oiiotool,
//                                         browsers and video editors do) gives back the
//                                         opaque render of the same frame
//   EXR and HDR files                     linear light, premultiplied alpha (OpenEXR's
//                                         convention), so that compositing in linear light
//                                         over the background gives back the opaque render
//
// Straight colours relative to a background are the only ones that composite back to the
// opaque render in encoded values: the figure blends with the floor in linear light, which
// encoded compositing cannot reproduce from a background-independent colour (up to 0.24
// off in the shadow, measured at frame 60 of the sample).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace kinema {

double srgb_to_linear(double encoded);  // 0..1 → 0..1

// An sRGB-encoded colour, components 0..1.
using Rgb = std::array<double, 3>;

// Makes a transparent frame from two drawings of it: `opaque_rgba`, drawn over
// `background`, and the alpha of `coverage`, drawn on a clear one. Rewrites `opaque_rgba`
// in place into straight alpha relative to `background` (see above). Both hold 4 bytes a
// pixel.
void straighten_alpha(std::span<std::uint8_t> opaque_rgba, std::span<const std::uint8_t> coverage,
                      const Rgb& background);

// Straight 8-bit RGBA relative to `background` → premultiplied linear RGBA floats, for
// linear formats. `out` holds 4 floats a pixel.
void straight_to_premultiplied_linear(std::span<const std::uint8_t> rgba, const Rgb& background,
                                      std::span<float> out);

}  // namespace kinema
