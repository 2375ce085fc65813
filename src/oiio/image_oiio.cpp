#include "kinema/oiio/image_oiio.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <system_error>

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/text.h"

namespace kinema {
namespace fs = std::filesystem;
namespace {
// Where to_image_buf leaves Pixels::background for write_image_atomic.
constexpr const char* background_attribute = "kinema:background";
}  // namespace

OIIO::ImageBuf to_image_buf(const Image& image) {
  OIIO::ImageBuf out(
      OIIO::ImageSpec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8));
  std::memcpy(out.localpixels(), image.data.data(), image.data.size());
  if (image.channels == 4) {
    // What the straight colours are relative to, for linear formats (color.h).
    const float background[3] = {float(image.background[0]), float(image.background[1]),
                                 float(image.background[2])};
    out.specmod().attribute(background_attribute, OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 3),
                            background);
  }
  return out;
}

namespace {
// The OpenImageIO writer for the format `path`'s extension names, able to write into memory;
// InputError otherwise.
std::unique_ptr<OIIO::ImageOutput> create_output(const std::string& path) {
  const std::string extension = fs::path(path).extension().string();
  if (extension.empty()) {
    throw InputError(path +
                     ": no file extension to choose an image format (.png, .jpg, .tif, .exr)");
  }
  auto output = OIIO::ImageOutput::create(path);
  if (!output || !output->supports("ioproxy")) {
    OIIO::geterror();  // clear OIIO's pending message; ours says it better
    throw InputError(path + ": unknown image format " + quote(extension) +
                     " (use .png, .jpg, .tif, .exr)");
  }
  return output;
}

// `image` encoded by OpenImageIO in the format `path`'s extension names.
std::string encode_oiio(const std::string& path, const OIIO::ImageBuf& image) {
  const OIIO::ImageSpec& in = image.spec();
  auto output = create_output(path);
  const auto fail = [&](const std::string& what) { throw InputError(path + ": " + what); };
  // OpenEXR and Radiance HDR hold linear light, premultiplied; the others straight
  // sRGB-encoded values as rendered (color.h).
  const std::string format = output->format_name();
  OIIO::ImageBuf linear;
  const OIIO::ImageBuf* source = &image;
  if ((format == "openexr" || format == "hdr") && in.format == OIIO::TypeDesc::UINT8 &&
      image.localpixels()) {
    if (in.nchannels == 4) {
      float background[3] = {1, 1, 1};
      in.getattribute(background_attribute, OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 3), background);
      linear.reset(OIIO::ImageSpec(in.width, in.height, 4, OIIO::TypeDesc::FLOAT));
      const std::size_t values = std::size_t(in.width) * in.height * 4;
      straight_to_premultiplied_linear(
          {static_cast<const std::uint8_t*>(image.localpixels()), values},
          {background[0], background[1], background[2]},
          {static_cast<float*>(linear.localpixels()), values});
    } else {
      OIIO::ImageBuf as_float;
      as_float.copy(image, OIIO::TypeDesc::FLOAT);
      linear = OIIO::ImageBufAlgo::colorconvert(as_float, "sRGB", "linear");
      if (linear.has_error()) fail(one_line(linear.geterror()));
    }
    source = &linear;
  }
  OIIO::ImageSpec spec = source->spec();
  spec.erase_attribute(background_attribute);
  if (source == &linear) {
    spec.set_format(OIIO::TypeDesc::HALF);
    spec.attribute("oiio:ColorSpace", "Linear");
  } else if (spec.nchannels == 4) {
    spec.attribute("oiio:UnassociatedAlpha", 1);  // TIFF: ExtraSamples = unassociated
  }
  // Encoded into memory, because the image plugins do not report failed writes (a full
  // disk left truncated PNGs behind): the file itself is written by checked system calls.
  std::vector<unsigned char> encoded;
  OIIO::Filesystem::IOVecOutput memory(encoded);
  if (!output->set_ioproxy(&memory)) fail(one_line(output->geterror()));
  if (!output->open(path, spec)) fail(one_line(output->geterror()));
  if (!source->write(output.get())) fail(one_line(source->geterror()));
  if (!output->close()) fail(one_line(output->geterror()));
  return std::string(reinterpret_cast<const char*>(encoded.data()), encoded.size());
}
}  // namespace

void check_oiio_writable_format(const std::string& path) { create_output(path); }

std::size_t write_image_atomic(const std::string& path, const OIIO::ImageBuf& image,
                               int png_level) {
  const OIIO::ImageSpec& in = image.spec();
  // kinema's own encoder for what it can take (png.h), OpenImageIO for the rest.
  const bool own_png = is_png_path(path) && in.format == OIIO::TypeDesc::UINT8 &&
                       (in.nchannels == 3 || in.nchannels == 4) && image.localpixels();
  const std::string encoded =
      own_png
          ? encode_png(static_cast<const std::uint8_t*>(image.localpixels()), in.width, in.height,
                       in.nchannels, std::ptrdiff_t(image.scanline_stride()), png_level)
          : encode_oiio(path, image);
  write_file_atomic(path, encoded);
  return encoded.size();
}

std::string encode_image(const std::string& path, const Image& image) {
  return encode_oiio(path, to_image_buf(image));
}

OIIO::ImageBuf read_image(const std::string& path) {
  check_path(path);
  if (!fs::exists(path)) throw InputError(path + ": no such file");
  // A damaged PNG is reported here in kinema's words, before libpng prints its own.
  if (const std::string bytes = read_file(path); bytes.starts_with("\x89PNG\r\n\x1a\n")) {
    if (const std::string damage = png_damage(bytes); !damage.empty())
      throw InputError(path + ": cannot read image: " + damage);
  }
  OIIO::ImageBuf image(path);
  // Read everything now, as float, so that errors surface here and not in compare().
  if (!image.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
    throw InputError(path + ": cannot read image: " + one_line(image.geterror()));
  }
  return image;
}

namespace {

// OpenImageIO's reader for the format `path`'s extension names, open on the file's bytes
// in `memory` when the reader can read from memory (else on the file, which read_file has
// checked), with
// alpha left straight. InputError when there is no such reader or it cannot open them.
std::unique_ptr<OIIO::ImageInput> open_oiio(const std::string& path,
                                            OIIO::Filesystem::IOMemReader& memory) {
  auto input = OIIO::ImageInput::create(path);
  if (!input) {
    OIIO::geterror();  // clear OIIO's pending message; ours says it better
    throw InputError(path + ": cannot read image: unknown image format " +
                     quote(fs::path(path).extension().string()));
  }
  if (input->supports("ioproxy")) input->set_ioproxy(&memory);
  OIIO::ImageSpec spec, config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // straight, as stored (image_oiio.h)
  if (!input->open(path, spec, config)) {
    throw InputError(path + ": cannot read image: " + input->geterror());
  }
  return input;
}

// An image of `spec` with its pixels not yet set (OpenImageIO zero-fills through an
// iterator, which cost as much as decoding), or InputError when the memory cannot be had
// (OpenImageIO then leaves the buffer null rather than throwing).
OIIO::ImageBuf uninitialised_image(const std::string& path, const OIIO::ImageSpec& spec) {
  OIIO::ImageBuf image(spec, OIIO::InitializePixels::No);
  if (!image.localpixels()) {
    OIIO::geterror();
    throw InputError(path + ": cannot read image: not enough memory for " +
                     std::to_string(spec.width) + "x" + std::to_string(spec.height) + " pixels");
  }
  return image;
}

void check_size(const std::string& path, int width, int height, int depth, int channels) {
  if (width < 1 || height < 1 || depth != 1) {
    throw InputError(path + ": cannot read image: " + std::to_string(width) + "x" +
                     std::to_string(height) + (depth != 1 ? " volume" : "") +
                     " images are not compared");
  }
  if (std::int64_t(width) * height > max_compared_pixels) {
    throw InputError(path + ": " + std::to_string(width) + "x" + std::to_string(height) +
                     " pixels is more than kinema compares (" +
                     std::to_string(max_compared_pixels) + " pixels, 16384x16384)");
  }
  if (channels < 1 || channels > max_compared_channels) {
    throw InputError(path + ": " + std::to_string(channels) +
                     " channels: kinema compares 1 to 4 (grey, grey and alpha, RGB, RGBA)");
  }
}

}  // namespace

ImageHeader read_image_header(const std::string& path, const std::string& bytes) {
  ImageHeader header;
  if (is_png_path(path)) {
    // A damaged or truncated PNG in kinema's words, the same as read_image gives (it walks
    // the chunks; nothing the image's size is allocated).
    if (bytes.starts_with("\x89PNG\r\n\x1a\n")) {
      if (const std::string damage = png_damage(bytes); !damage.empty())
        throw InputError(path + ": cannot read image: " + damage);
    }
    try {
      png_layout(bytes, header.png_layout);
    } catch (const std::runtime_error& e) {  // libspng's, or not a PNG
      throw InputError(path + ": cannot read image: " + e.what() +
                       (bytes.empty() ? " (the file is empty)" : ""));
    }
    const PngLayout& layout = header.png_layout;
    header.png = true;
    check_size(path, layout.width, layout.height, 1, layout.channels);
    header.spec = OIIO::ImageSpec(
        layout.width, layout.height, layout.channels,
        layout.bytes_per_value == 2 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8);
    return header;
  }
  OIIO::Filesystem::IOMemReader memory(bytes.data(), bytes.size());
  const auto input = open_oiio(path, memory);
  const OIIO::ImageSpec& spec = input->spec();
  check_size(path, spec.width, spec.height, spec.depth, spec.nchannels);
  const bool integer =
      spec.format == OIIO::TypeDesc::UINT8 || spec.format == OIIO::TypeDesc::UINT16;
  header.spec =
      OIIO::ImageSpec(spec.width, spec.height, spec.nchannels,
                      integer && spec.channelformats.empty() ? spec.format : OIIO::TypeDesc::FLOAT);
  return header;
}

OIIO::ImageBuf decode_image(const std::string& path, const std::string& bytes,
                            const ImageHeader& header, std::vector<std::uint8_t>* storage) {
  const OIIO::ImageSpec& spec = header.spec;
  if (!header.png) {
    OIIO::Filesystem::IOMemReader memory(bytes.data(), bytes.size());
    const auto input = open_oiio(path, memory);
    const OIIO::ImageSpec& found = input->spec();
    if (found.width != spec.width || found.height != spec.height ||
        found.nchannels != spec.nchannels) {
      throw InputError(path + ": cannot read image: its header changed while it was read");
    }
    OIIO::ImageBuf image = uninitialised_image(path, spec);
    if (!input->read_image(0, 0, 0, spec.nchannels, spec.format, image.localpixels())) {
      throw InputError(path + ": cannot read image: " + input->geterror());
    }
    return image;
  }
  try {
    if (storage) {
      storage->resize(header.png_layout.size_bytes);
      decode_png(bytes, header.png_layout, storage->data());
      return OIIO::ImageBuf(spec, storage->data());
    }
    OIIO::ImageBuf image = uninitialised_image(path, spec);
    decode_png(bytes, header.png_layout, static_cast<std::uint8_t*>(image.localpixels()));
    return image;
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {  // libspng's
    throw InputError(path + ": cannot read image: " + e.what());
  }
}

OIIO::ImageBuf decode_image(const std::string& path, const std::string& bytes,
                            std::vector<std::uint8_t>* storage) {
  return decode_image(path, bytes, read_image_header(path, bytes), storage);
}

namespace {

// ImageBufAlgo::compare's figures for two 8-bit images in memory, computed directly: the
// same values as OpenImageIO gives (tests/image/image_test.cpp checks them against it on
// rendered frames) in a fraction of its time, which cost more than decoding both images
// (bench/RESULTS.md, "Comparing directories"). False, computing nothing, for any other pair
// of images.
bool compare_8bit(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b,
                  const CompareThresholds& thresholds, CompareResult& result) {
  const OIIO::ImageSpec& spec = a.spec();
  if (spec.format != OIIO::TypeDesc::UINT8 || b.spec().format != OIIO::TypeDesc::UINT8 ||
      !a.localpixels() || !b.localpixels() || spec.depth > 1 || spec.x != 0 || spec.y != 0 ||
      b.spec().x != 0 || b.spec().y != 0) {
    return false;
  }
  const int channels = spec.nchannels;
  // Each difference of two levels as OpenImageIO computes it: both values converted to
  // float (v / 255) and subtracted, so that thresholds compare exactly as they do there.
  static const std::array<float, 256> level = [] {
    std::array<float, 256> table{};
    for (int v = 0; v < 256; ++v) table[std::size_t(v)] = float(v) * (1.0f / 255.0f);
    return table;
  }();
  const float fail = float(thresholds.fail), warn = float(thresholds.warn);
  double total = 0.0, total_squares = 0.0;
  float largest = 0.0f;
  long long over_fail = 0, over_warn = 0;
  const auto* pa = static_cast<const std::uint8_t*>(a.localpixels());
  const auto* pb = static_cast<const std::uint8_t*>(b.localpixels());
  const std::ptrdiff_t stride_a = std::ptrdiff_t(a.scanline_stride());
  const std::ptrdiff_t stride_b = std::ptrdiff_t(b.scanline_stride());
  for (int y = 0; y < spec.height; ++y) {
    const std::uint8_t* ra = pa + y * stride_a;
    const std::uint8_t* rb = pb + y * stride_b;
    // Rows that match byte for byte (most of a frame: background, floor) add nothing.
    if (std::memcmp(ra, rb, std::size_t(spec.width) * channels) == 0) continue;
    for (int x = 0; x < spec.width; ++x) {
      bool failed = false, warned = false;
      for (int c = 0; c < channels; ++c) {
        const std::size_t i = std::size_t(x) * channels + c;
        if (ra[i] == rb[i]) continue;
        const float f = std::fabs(level[ra[i]] - level[rb[i]]);
        total += f;
        total_squares += double(f) * f;
        if (f > largest) {
          largest = f;
          result.max_x = x;
          result.max_y = y;
          result.max_channel = c;
        }
        failed = failed || f > fail;
        warned = warned || f > warn;
      }
      over_fail += failed;
      over_warn += warned;
    }
  }
  const double values = double(spec.width) * spec.height * channels;
  result.mean_error = values > 0 ? total / values : 0.0;
  result.rms_error = values > 0 ? std::sqrt(total_squares / values) : 0.0;
  // As OpenImageIO: 20 log10(1 / RMS), infinite for identical images.
  result.peak_snr_db = result.rms_error > 0 ? 20.0 * std::log10(1.0 / result.rms_error)
                                            : std::numeric_limits<double>::infinity();
  result.max_error = largest;
  result.pixels_over = over_fail;
  result.pixels_over_warn = over_warn;
  return true;
}

}  // namespace

int compared_channels(const OIIO::ImageSpec& a, const OIIO::ImageSpec& b) {
  if (a.width != b.width || a.height != b.height) return 0;
  if (a.nchannels == b.nchannels) return a.nchannels;
  const int colour = std::min(a.nchannels, b.nchannels);
  const int wider = std::max(a.nchannels, b.nchannels);
  return (colour == 3 || colour == 1) && wider == colour + 1 ? colour : 0;
}

void check_comparable(const OIIO::ImageSpec& a, const OIIO::ImageSpec& b, const std::string& what) {
  if (compared_channels(a, b) > 0) return;
  const auto size = [](const OIIO::ImageSpec& spec) {
    return std::to_string(spec.width) + "x" + std::to_string(spec.height) + " with " +
           std::to_string(spec.nchannels) + (spec.nchannels == 1 ? " channel" : " channels");
  };
  throw InputError(what + " differ in size: " + size(a) + " against " + size(b));
}

CompareResult compare_images(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b,
                             const CompareThresholds& thresholds, const std::string& what,
                             int threads) {
  const OIIO::ImageSpec& sa = a.spec();
  const OIIO::ImageSpec& sb = b.spec();
  const int channels = compared_channels(sa, sb);
  if (channels > 0 && channels != std::max(sa.nchannels, sb.nchannels)) {
    // The colour channels of the one with alpha, against the other whole.
    const bool a_has_alpha = sa.nchannels > channels;
    const OIIO::ImageBuf colour =
        OIIO::ImageBufAlgo::channels(a_has_alpha ? a : b, channels, {}, {}, {}, false, threads);
    CompareResult result = a_has_alpha ? compare_images(colour, b, thresholds, what, threads)
                                       : compare_images(a, colour, thresholds, what, threads);
    result.alpha_ignored = true;
    return result;
  }
  check_comparable(sa, sb, what);
  CompareResult result;
  if (!compare_8bit(a, b, thresholds, result)) {
    const auto oiio = OIIO::ImageBufAlgo::compare(a, b, float(thresholds.fail),
                                                  float(thresholds.warn), OIIO::ROI(), threads);
    // oiio.error only says that some value was over the threshold; the sizes were checked.
    result.mean_error = oiio.meanerror;
    result.rms_error = oiio.rms_error;
    result.peak_snr_db = oiio.PSNR;
    result.max_error = oiio.maxerror;
    result.max_x = oiio.maxx;
    result.max_y = oiio.maxy;
    result.max_channel = oiio.maxc;
    result.pixels_over = (long long)oiio.nfail;
    result.pixels_over_warn = (long long)oiio.nwarn;
  }
  result.pixel_count = (long long)sa.width * sa.height;
  // As idiff 2.4 decides (checked against it): FAIL when the failing pixels exceed
  // failpercent of all pixels, or when some pixel fails and a value is off by more than
  // hardfail. With no value over `fail`, hardfail has no say, even if it is below `fail`.
  result.passed =
      !(double(result.pixels_over) > thresholds.fail_percent / 100.0 * result.pixel_count ||
        (result.pixels_over > 0 && result.max_error > thresholds.hard_fail));
  // A warning on the same terms, for a comparison that passed.
  result.warned =
      result.passed &&
      (double(result.pixels_over_warn) > thresholds.warn_percent / 100.0 * result.pixel_count ||
       (result.pixels_over_warn > 0 && result.max_error > thresholds.hard_warn));
  return result;
}

OIIO::ImageBuf difference_image(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b,
                                double fail_threshold) {
  const int width = a.spec().width, height = a.spec().height;
  const int channels = std::min(3, std::min(a.nchannels(), b.nchannels()));
  OIIO::ImageBuf out(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::UINT8));
  std::vector<float> pa(std::size_t(a.nchannels())), pb(std::size_t(b.nchannels()));
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      a.getpixel(x, y, pa.data(), a.nchannels());
      b.getpixel(x, y, pb.data(), b.nchannels());
      float luminance = 0.0f, largest = 0.0f;
      float difference[3] = {0, 0, 0};
      for (int c = 0; c < channels; ++c) {
        difference[c] = std::fabs(pa[c] - pb[c]);
        largest = std::max(largest, difference[c]);
        luminance += pb[c] / float(channels);
      }
      if (a.nchannels() > 3 && b.nchannels() > 3)
        largest = std::max(largest, std::fabs(pa[3] - pb[3]));
      float rgb[3];
      if (largest > fail_threshold) {
        rgb[0] = 1.0f, rgb[1] = 0.0f, rgb[2] = 1.0f;  // magenta: over the threshold
      } else {
        for (int c = 0; c < 3; ++c) {
          const float d = c < channels ? difference[c] : 0.0f;
          rgb[c] = std::min(1.0f, 0.3f * luminance + 4.0f * d);
        }
      }
      out.setpixel(x, y, rgb, 3);
    }
  }
  return out;
}

OIIO::ImageBuf highlighted_difference_image(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b,
                                            double fail_threshold) {
  const int width = a.spec().width, height = a.spec().height;
  const int na = a.nchannels(), nb = b.nchannels();
  // Whole images as floats at once: getpixel() per pixel took 40 ms at 640x480.
  std::vector<float> pa(std::size_t(width) * height * na), pb(std::size_t(width) * height * nb);
  a.get_pixels(a.roi(), OIIO::TypeDesc::FLOAT, pa.data());
  b.get_pixels(b.roi(), OIIO::TypeDesc::FLOAT, pb.data());
  OIIO::ImageBuf out(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::UINT8));
  auto* rgb = static_cast<std::uint8_t*>(out.localpixels());
  const int colour = std::min(3, std::min(na, nb));
  const bool alpha = na > 3 && nb > 3;
  for (std::size_t i = 0, n = std::size_t(width) * height; i < n; ++i) {
    const float* x = &pa[i * na];
    const float* y = &pb[i * nb];
    float largest = 0.0f, luminance = 0.0f;
    for (int c = 0; c < colour; ++c) {
      largest = std::max(largest, std::fabs(x[c] - y[c]));
      luminance += y[c] / float(colour);
    }
    if (alpha) largest = std::max(largest, std::fabs(x[3] - y[3]));
    std::uint8_t* p = rgb + i * 3;
    if (largest > fail_threshold) {
      p[0] = 255, p[1] = 0, p[2] = 255;  // magenta: over the threshold
    } else if (largest > 0.0f) {
      // One level (1/255) gives (184, 64, 0) against a ghost of at most 51: plain to see.
      const float amount = std::min(1.0f, largest * 64.0f);
      p[0] = std::uint8_t(std::lround(160.0f + 95.0f * amount));
      p[1] = std::uint8_t(std::lround(255.0f * amount));
      p[2] = 0;
    } else {
      p[0] = p[1] = p[2] = std::uint8_t(std::lround(std::clamp(luminance, 0.0f, 1.0f) * 51.0f));
    }
  }
  return out;
}

}  // namespace kinema
