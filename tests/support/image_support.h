// Small images made in code, for the image and comparison tests.
#pragma once

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

namespace kinema::test {

// An 8-bit image of `channels` (3 or 4) with every colour channel at `value` (0..1) and
// alpha opaque.
inline OIIO::ImageBuf flat(int width, int height, float value, int channels = 3) {
  OIIO::ImageBuf image(OIIO::ImageSpec(width, height, channels, OIIO::TypeDesc::UINT8));
  const float values[4] = {value, value, value, 1.0f};
  OIIO::ImageBufAlgo::fill(image, {values, channels});
  return image;
}

// Sets the colour of one pixel to grey `value`.
inline void set(OIIO::ImageBuf& image, int x, int y, float value) {
  const float rgb[3] = {value, value, value};
  image.setpixel(x, y, rgb, 3);
}

}  // namespace kinema::test
