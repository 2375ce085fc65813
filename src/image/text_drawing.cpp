// Text drawn with FreeType (draw_text and text_width in image.h). The steps are those of
// OpenImageIO 2.4's render_text and text_size (src/libOpenImageIO/imagebufalgo_draw.cpp),
// which drew kinema's text before, so that labels, strips and plots stay the same to the
// bit (tests/image/text_drawing_test.cpp compares the two): the same pixel size, each glyph
// rendered by FT_Load_Char at its default hinting, the pen advanced by whole pixels, the
// box and the alignment rules below, and coverage blended over the image in floats.
#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <filesystem>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "kinema/base/error.h"
#include "kinema/image/image.h"

namespace kinema {
namespace {

// The box around a text's glyph bitmaps, relative to the pen's start on the baseline: x
// from x0 to x1 - 1, y from y0 to y1 - 1 (y down). One pixel wider and taller than the
// bitmaps reach, as OpenImageIO's text_size makes it.
struct TextBox {
  int x0 = std::numeric_limits<int>::max(), y0 = std::numeric_limits<int>::max();
  int x1 = std::numeric_limits<int>::min(), y1 = std::numeric_limits<int>::min();
  bool empty() const { return x1 < x0; }
  int width() const { return empty() ? 0 : x1 - x0; }
  int height() const { return empty() ? 0 : y1 - y0; }
};

// UTF-8 to code points; a malformed byte is skipped.
std::vector<char32_t> code_points(std::string_view text) {
  std::vector<char32_t> out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = static_cast<unsigned char>(text[i]);
    const int length = byte < 0x80         ? 1
                       : (byte >> 5) == 6  ? 2
                       : (byte >> 4) == 14 ? 3
                       : (byte >> 3) == 30 ? 4
                                           : 0;
    if (length == 0 || i + length > text.size()) {
      ++i;
      continue;
    }
    char32_t c = length == 1 ? byte : byte & (0x7F >> length);
    bool valid = true;
    for (int k = 1; k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      valid = valid && (next & 0xC0) == 0x80;
      c = (c << 6) | (next & 0x3F);
    }
    i += valid ? length : 1;
    if (valid) out.push_back(c);
  }
  return out;
}

// The one face of the label font, opened once. FreeType's faces are not thread-safe, and
// frames are labelled on the encoding workers: every use holds the lock.
class Font {
 public:
  static Font& instance() {
    static Font font;
    return font;
  }
  std::unique_lock<std::mutex> lock() { return std::unique_lock(mutex_); }

  // The face at `size` pixels; InputError when the font cannot be used.
  FT_Face at_size(int size) {
    if (!face_) open();
    if (FT_Set_Pixel_Sizes(face_, 0, FT_UInt(std::max(size, 1))) != 0)
      throw InputError(std::string(label_font_path) + ": cannot set the font size to " +
                       std::to_string(size));
    return face_;
  }

 private:
  Font() = default;
  ~Font() {
    if (face_) FT_Done_Face(face_);
    if (library_) FT_Done_FreeType(library_);
  }
  void open() {
    if (!std::filesystem::exists(label_font_path)) {
      throw InputError(std::string(label_font_path) +
                       ": font missing (install the Debian package fonts-dejavu-core)");
    }
    if (!library_ && FT_Init_FreeType(&library_) != 0)
      throw InputError(std::string(label_font_path) + ": cannot initialise FreeType");
    if (FT_New_Face(library_, label_font_path, 0, &face_) != 0) {
      face_ = nullptr;
      throw InputError(std::string(label_font_path) + ": cannot read the font");
    }
  }
  std::mutex mutex_;
  FT_Library library_ = nullptr;
  FT_Face face_ = nullptr;
};

// The box of `text` (as OpenImageIO's text_size: a newline starts a line `size` lower).
TextBox measure(FT_Face face, const std::vector<char32_t>& text, int size) {
  TextBox box;
  int x = 0, y = 0;
  const FT_GlyphSlot slot = face->glyph;
  for (const char32_t c : text) {
    if (c == '\n') {
      x = 0;
      y += size;
      continue;
    }
    if (FT_Load_Char(face, c, FT_LOAD_RENDER) != 0) continue;  // no glyph: skipped
    box.y0 = std::min(box.y0, y - slot->bitmap_top);
    box.y1 = std::max(box.y1, y + int(slot->bitmap.rows) - slot->bitmap_top + 1);
    box.x0 = std::min(box.x0, x + slot->bitmap_left);
    box.x1 = std::max(box.x1, x + int(slot->bitmap.width) + slot->bitmap_left + 1);
    x += int(slot->advance.x >> 6);
  }
  return box;
}

}  // namespace

int text_width(std::string_view text, int size) {
  Font& font = Font::instance();
  const auto lock = font.lock();
  return measure(font.at_size(size), code_points(text), size).width();
}

void draw_text(Image& image, int x, int y, std::string_view text, int size, const Rgb& color,
               AlignX align_x, AlignY align_y) {
  Font& font = Font::instance();
  const auto lock = font.lock();
  const FT_Face face = font.at_size(size);
  const std::vector<char32_t> points = code_points(text);
  TextBox box = measure(face, points, size);
  if (box.empty()) return;
  if (align_x == AlignX::right) x -= box.width();
  if (align_x == AlignX::center) x -= box.width() / 2 + box.x0;
  // As OpenImageIO 2.4 has them (2.5 changed top and bottom to the box's own edges).
  if (align_y == AlignY::top) y += box.height();
  if (align_y == AlignY::bottom) y -= box.height();
  if (align_y == AlignY::center) y -= box.height() / 2 + box.y0;
  box.x0 += x, box.x1 += x, box.y0 += y, box.y1 += y;

  // Each glyph's coverage into the box, a later glyph's bitmap replacing what an earlier
  // one left where the two overlap (as OpenImageIO sets the pixels).
  const int box_width = box.width();
  std::vector<float> coverage(std::size_t(box_width) * box.height(), 0.0f);
  const FT_GlyphSlot slot = face->glyph;
  const int start_x = x;
  for (const char32_t c : points) {
    if (c == '\r') continue;
    if (c == '\n') {
      x = start_x;
      y += size;
      continue;
    }
    if (FT_Load_Char(face, c, FT_LOAD_RENDER) != 0) continue;
    for (int j = 0; j < int(slot->bitmap.rows); ++j) {
      const int ry = y + j - slot->bitmap_top;
      for (int i = 0; i < int(slot->bitmap.width); ++i) {
        const int rx = x + i + slot->bitmap_left;
        coverage[std::size_t(ry - box.y0) * box_width + (rx - box.x0)] =
            slot->bitmap.buffer[slot->bitmap.pitch * j + i] / 255.0f;
      }
    }
    x += int(slot->advance.x >> 6);
  }

  // Over the image: colour = coverage * ink + (1 - coverage) * colour, an alpha towards
  // opaque, in floats of the 8-bit values.
  const int channels = image.channels;
  const float ink[4] = {float(color[0]), float(color[1]), float(color[2]), 1.0f};
  for (int py = std::max(box.y0, 0); py < std::min(box.y1, image.height); ++py) {
    for (int px = std::max(box.x0, 0); px < std::min(box.x1, image.width); ++px) {
      const float value = coverage[std::size_t(py - box.y0) * box_width + (px - box.x0)];
      std::uint8_t* p = image.pixel(px, py);
      for (int c = 0; c < channels; ++c) {
        const float under = float(p[c]) * (1.0f / 255.0f);
        p[c] = to_level(value * ink[std::min(c, 3)] + (1.0f - value) * under);
      }
    }
  }
}

}  // namespace kinema
