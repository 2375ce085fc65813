#include "kinema/image/image.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/file_kind.h"
#include "kinema/base/text.h"
#include "kinema/oiio/oiio_module.h"

namespace kinema {
namespace fs = std::filesystem;

Image::Image(int width_px, int height_px, int channel_count)
    : width(width_px),
      height(height_px),
      channels(channel_count),
      data(std::size_t(width_px) * height_px * channel_count, 0) {}

Image to_image(const Pixels& pixels, int channels) {
  Image image;
  to_image(pixels, channels, image);
  return image;
}

void to_image(const Pixels& pixels, int channels, Image& image) {
  if (channels != 3 && channels != 4) throw std::invalid_argument("to_image: 3 or 4 channels");
  image.width = pixels.width;
  image.height = pixels.height;
  image.channels = channels;
  image.background = pixels.background;
  const std::size_t count = std::size_t(pixels.width) * pixels.height;
  image.data.resize(count * channels);  // memory kept from frame to frame
  std::uint8_t* out = image.data.data();
  const std::uint8_t* in = pixels.rgba.data();
  if (channels == 4) {
    std::memcpy(out, in, count * 4);
  } else {
    // Every frame of a sequence passes here: written for 3 channels, the loop takes a third
    // of the time it took with the count a variable (bench/RESULTS.md, "Encoding one frame").
    for (std::size_t i = 0; i < count; ++i, out += 3, in += 4) {
      out[0] = in[0];
      out[1] = in[1];
      out[2] = in[2];
    }
  }
}

std::uint8_t to_level(float value) {
  // OpenImageIO's float to 8-bit conversion (fmath.h, scaled_conversion): scaled, rounded
  // half away from zero, clamped, truncated.
  float s = value * 255.0f;
  s += s < 0 ? -0.5f : 0.5f;
  return std::uint8_t(std::clamp(s, 0.0f, 255.0f));
}

void fill(Image& image, const std::array<float, 3>& rgb) {
  fill(image, rgb, {0, 0, image.width, image.height});
}

void fill(Image& image, const std::array<float, 3>& rgb, PixelBox box) {
  const int x0 = std::max(box.x0, 0), x1 = std::min(box.x1, image.width);
  const int y0 = std::max(box.y0, 0), y1 = std::min(box.y1, image.height);
  const std::uint8_t value[4] = {to_level(rgb[0]), to_level(rgb[1]), to_level(rgb[2]), 255};
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x)
      std::memcpy(image.pixel(x, y), value, std::size_t(image.channels));
  }
}

void paste(Image& image, int x, int y, const Image& source) {
  const int x0 = std::max(x, 0), x1 = std::min(x + source.width, image.width);
  const int y0 = std::max(y, 0), y1 = std::min(y + source.height, image.height);
  if (x0 >= x1 || source.channels != image.channels) return;
  for (int row = y0; row < y1; ++row) {
    std::memcpy(image.pixel(x0, row), source.pixel(x0 - x, row - y),
                std::size_t(x1 - x0) * image.channels);
  }
}

namespace {
// `text` split at runs of two or more spaces.
std::vector<std::string> label_fields(std::string_view text) {
  std::vector<std::string> fields;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t gap = text.find("  ", at);
    if (gap == std::string_view::npos) gap = text.size();
    if (gap > at) fields.emplace_back(text.substr(at, gap - at));
    at = text.find_first_not_of(' ', gap);
    if (at == std::string_view::npos) break;
  }
  return fields;
}
}  // namespace

std::string fit_text_middle(std::string_view text, int size, int max_width) {
  if (text_width(text, size) <= max_width) return std::string(text);
  // Whole UTF-8 characters only: cut points never fall on a continuation byte.
  std::vector<std::size_t> starts;
  for (std::size_t i = 0; i < text.size(); ++i)
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) starts.push_back(i);
  // Three dots, not U+2026: what the golden images show (OpenImageIO 2.4, which drew the
  // strips before, drew U+2026 as "&": it kept the low byte).
  const std::string ellipsis = "...";
  for (std::size_t keep = starts.size(); keep-- > 0;) {
    const std::size_t head = (keep + 1) / 2, tail = keep / 2;
    std::string fitted(text.substr(0, head < starts.size() ? starts[head] : text.size()));
    fitted += ellipsis;
    if (tail > 0) fitted += text.substr(starts[starts.size() - tail]);
    if (text_width(fitted, size) <= max_width) return fitted;
  }
  return ellipsis;
}

LabelLayout label_layout(int width, int height, std::string_view text) {
  const int side = std::min(width, height);
  LabelLayout layout;
  // 1/28 of the smaller side, and at least 11 px unless that is over an eighth of it (a
  // 64x48 frame gets 6 px, a strip's 80x60 cell 7 px: more would cover the feet).
  layout.size_px = std::max({side / 28, std::min(11, side / 8), 1});
  layout.margin_px = std::max(std::min(4, side / 12), layout.size_px / 2);
  const int room = width - 2 * layout.margin_px;
  std::vector<std::string> fields = label_fields(text);
  const auto joined = [&] {
    std::string s;
    for (const std::string& f : fields) s += (s.empty() ? "" : "   ") + f;
    return s;
  };
  // The text as given while it fits (its own spacing), else fewer fields.
  layout.text = std::string(text);
  while (fields.size() > 1 && text_width(layout.text, layout.size_px) > room) {
    fields.pop_back();
    layout.text = joined();
  }
  while (layout.size_px > 6 && text_width(layout.text, layout.size_px) > room) --layout.size_px;
  return layout;
}

void draw_label(Image& image, std::string_view text, double background_luminance) {
  const LabelLayout layout = label_layout(image.width, image.height, text);
  // Dark text on a light background and light on dark; an opaque alpha where there is one.
  const double ink = background_luminance > 0.45 ? 0.08 : 0.95;
  draw_text(image, layout.margin_px, image.height - layout.margin_px, layout.text, layout.size_px,
            {ink, ink, ink});
}

bool is_png_path(std::string_view path) { return file_kind_for_path(path) == FileKind::png; }

void check_writable_format(const std::string& path) {
  if (is_png_path(path)) return;  // kinema's own encoder: no need to load OpenImageIO
  oiio_module().check_writable_format(path);
}

std::size_t write_image_atomic(const std::string& path, const Image& image, int png_level) {
  // kinema's own encoder, several times faster than OpenImageIO's PNG plugin (png.h). Chosen
  // by the extension, as OpenImageIO chooses its plugin, without looking one up per frame.
  const std::string encoded =
      is_png_path(path) ? encode_png(image.data.data(), image.width, image.height, image.channels,
                                     std::ptrdiff_t(image.row_bytes()), png_level)
                        : oiio_module().encode_image(path, image);
  write_file_atomic(path, encoded);
  return encoded.size();
}

std::string format_comparison(const CompareResult& r, const CompareThresholds& t) {
  static const char* channel_names[] = {"R", "G", "B", "A"};
  char text[512];
  std::snprintf(
      text, sizeof text,
      "  Mean error = %.6g\n"
      "  RMS error = %.6g\n"
      "  Peak SNR = %.6g\n"
      "  Max error = %.6g @ (%d, %d, %s)\n"
      "  %lld pixels (%.3g%%) over %g\n"
      "%s"
      "%s\n",
      r.mean_error, r.rms_error, r.peak_snr_db, r.max_error, r.max_x, r.max_y,
      r.max_channel >= 0 && r.max_channel < 4 ? channel_names[r.max_channel] : "?", r.pixels_over,
      r.percent_over(), t.fail,
      r.alpha_ignored ? "  Colour channels only: one image has alpha, the other none\n" : "",
      !r.passed  ? "FAIL"
      : r.warned ? "WARNING"
                 : "PASS");
  return text;
}

}  // namespace kinema
