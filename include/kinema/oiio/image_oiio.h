// Images through OpenImageIO: formats other than PNG written (atomically), images read
// back, and two images compared the way OIIO's `idiff` does. The `kinema` program does not
// link this (its load cost: oiio_module.h); it reaches it through oiio_module.h, and tests
// link it.
#pragma once

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/image/image.h"

namespace kinema {

// An 8-bit ImageBuf holding a copy of `image` (its background kept for linear formats).
OIIO::ImageBuf to_image_buf(const Image& image);

// `image` encoded by OpenImageIO in the format `path`'s extension names, in memory (the
// bytes write_image_atomic writes for a format other than PNG). InputError "path: ..."
// when OpenImageIO cannot write that format or the encoding fails.
std::string encode_image(const std::string& path, const Image& image);

// check_writable_format (image.h) for any format, asking OpenImageIO: InputError
// "path: ..." unless it can write the format `path`'s extension names into memory.
void check_oiio_writable_format(const std::string& path);

// write_image_atomic (image.h) for an ImageBuf of any pixel type: 8-bit RGB and RGBA PNGs
// through encode_png, the rest through OpenImageIO.
std::size_t write_image_atomic(const std::string& path, const OIIO::ImageBuf& image,
                               int png_level = default_png_level);

// Reads a whole image into memory, as floats (premultiplied, as OpenImageIO reads). For
// tests and tools; comparisons decode with decode_image. Throws InputError("path: ...").
OIIO::ImageBuf read_image(const std::string& path);

// What decoding an image for a comparison makes, read from its header alone.
struct ImageHeader {
  // Width, height, channels and the pixel type it decodes to: UINT8 or UINT16 for 8- and
  // 16-bit files (integers stay integers), FLOAT for the rest. Origin 0, 0.
  OIIO::ImageSpec spec;
  bool png = false;
  PngLayout png_layout;  // when png
  std::size_t decoded_bytes() const { return spec.image_bytes(); }
};

// The header of the image in `bytes`, the contents of the file `path`, in the format that
// `path`'s extension names: a file named .png is decoded by libspng (png.h) whatever its
// colour type and depth, and must be a PNG (a JPEG named .png is refused, not guessed
// at); any other format by OpenImageIO's reader for that extension. InputError
// "path: cannot read image: ..." when it is not such an image, and "path: WxH pixels is
// more than kinema compares ..." over max_compared_pixels or max_compared_channels
// (image.h), before anything the size of the image is allocated.
ImageHeader read_image_header(const std::string& path, const std::string& bytes);

// The image itself, for comparing, with one convention whatever the format (both modes of
// `kinema diff` read through here): values as stored, alpha straight (not premultiplied:
// colour under zero alpha is kept), no colour conversion, 8- and 16-bit values as
// integers. With `storage`, a PNG's pixels go there (reused from call to call: fresh memory
// costs more in page faults than decoding) and the image refers to them, so `storage` must
// outlive it. Throws InputError("path: ...") when it cannot.
OIIO::ImageBuf decode_image(const std::string& path, const std::string& bytes,
                            const ImageHeader& header,
                            std::vector<std::uint8_t>* storage = nullptr);
// The same, reading the header first.
OIIO::ImageBuf decode_image(const std::string& path, const std::string& bytes,
                            std::vector<std::uint8_t>* storage = nullptr);

// InputError "`what` differ in size: WxH with N channels against ..." unless images of
// these sizes can be compared (compared_channels below).
void check_comparable(const OIIO::ImageSpec& a, const OIIO::ImageSpec& b, const std::string& what);

// How many channels of two images of this size are compared: all when they have as many;
// the colour channels when one has one channel more, an alpha (RGB and RGBA, grey and grey
// with alpha), as an opaque picture saved with and without alpha is the same picture; 0
// when they cannot be compared (other sizes or channels).
int compared_channels(const OIIO::ImageSpec& a, const OIIO::ImageSpec& b);

// Compares with OIIO::ImageBufAlgo::compare, on `threads` threads (0: OpenImageIO's pool,
// all cores; 1 when the caller runs many comparisons on threads of its own). The images may
// hold any pixel type (values compare as 0..1). Throws InputError when the images differ in
// size, or in channels beyond an alpha (compared_channels; `what` names them in the message).
CompareResult compare_images(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b,
                             const CompareThresholds& thresholds,
                             const std::string& what = "images", int threads = 0);

// A difference image a person can read: B dimmed to a grey ghost for context, the
// absolute difference added on top amplified 4x, and every pixel over `fail_threshold`
// marked in magenta. RGB, 8-bit, the size of the inputs.
OIIO::ImageBuf difference_image(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b,
                                double fail_threshold);

// A difference image in which a change of one level in 255 shows: B dimmed to a dark grey
// ghost, every differing pixel at least half-bright red rising to yellow with the size of
// the difference (amplified 64x), and every pixel over `fail_threshold` in magenta. RGB,
// 8-bit, the size of the inputs. For reports, where a person looks for where it changed.
OIIO::ImageBuf highlighted_difference_image(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b,
                                            double fail_threshold);

}  // namespace kinema
