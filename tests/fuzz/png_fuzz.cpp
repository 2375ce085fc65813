// libFuzzer target: the PNG decoder path of `kinema diff` (read_image_header, then
// decode_image, image_oiio.h), as both modes run it on a file named .png. Any input either
// throws InputError (not a PNG, damaged, over the pixel limit of image.h) or gives a header
// within the limits and an image of exactly that header, decoded the same twice, equal to
// itself in compare_images and, for 8-bit RGB and RGBA, surviving encode_png and decoding
// back unchanged; nothing else. Run through scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "kinema/base/error.h"
#include "kinema/image/png.h"
#include "kinema/oiio/image_oiio.h"

namespace {
// Images whose pixels would take more than this are checked up to their header only, so
// that the fuzzer spends its time in the decoder rather than in zero-filled memory (the
// limit itself is max_compared_pixels, which the header check enforces).
constexpr std::size_t decoded_bytes_fuzzed = std::size_t(16) << 20;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const std::string path = "fuzz.png";
  try {
    const kinema::ImageHeader header = kinema::read_image_header(path, bytes);
    const OIIO::ImageSpec& spec = header.spec;
    if (!header.png || spec.width < 1 || spec.height < 1 ||
        std::int64_t(spec.width) * spec.height > kinema::max_compared_pixels ||
        spec.nchannels < 1 || spec.nchannels > kinema::max_compared_channels ||
        header.decoded_bytes() != header.png_layout.size_bytes)
      std::abort();
    if (header.decoded_bytes() > decoded_bytes_fuzzed) return 0;
    std::vector<std::uint8_t> storage;
    const OIIO::ImageBuf image = kinema::decode_image(path, bytes, header, &storage);
    const OIIO::ImageSpec& decoded = image.spec();
    if (decoded.width != spec.width || decoded.height != spec.height ||
        decoded.nchannels != spec.nchannels || decoded.format != spec.format)
      std::abort();
    const OIIO::ImageBuf again = kinema::decode_image(path, bytes, header);
    if (std::memcmp(image.localpixels(), again.localpixels(), header.decoded_bytes()) != 0)
      std::abort();
    const kinema::CompareResult self = kinema::compare_images(image, again, {}, "fuzz", 1);
    if (!self.passed || self.max_error != 0.0) std::abort();
    if (spec.format == OIIO::TypeDesc::UINT8 && spec.nchannels >= 3) {
      const std::string png = kinema::encode_png(
          static_cast<const std::uint8_t*>(image.localpixels()), spec.width, spec.height,
          spec.nchannels, std::ptrdiff_t(spec.width) * spec.nchannels);
      const OIIO::ImageBuf back = kinema::decode_image(path, png);
      if (back.spec().nchannels != spec.nchannels ||
          std::memcmp(back.localpixels(), image.localpixels(), header.decoded_bytes()) != 0)
        std::abort();
    }
  } catch (const kinema::InputError&) {
  }
  return 0;
}
