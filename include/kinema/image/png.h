// PNG files in memory, made quickly from rendered frames: 8-bit RGB or RGBA, non-interlaced,
// sRGB; and read back quickly for comparisons. Needs no OpenGL and no OpenImageIO.
//
// The default level (1) is ISA-L's igzip on rows with PNG filter Sub when kinema is built
// with ISA-L: the fastest encoder within the size budget, end to end too; every other level
// (and level 1 without ISA-L) is libdeflate's on rows with filter None, since kinema's
// frames are mostly flat background and floor, which DEFLATE's LZ77 already takes apart
// (bench/RESULTS.md, "Encoding one frame").
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace kinema {

// Levels follow zlib's scale (libdeflate's; igzip's level 1 for 1): 0 stores the rows
// uncompressed (DEFLATE "stored" blocks: fastest, about width * height * channels bytes),
// 1 is the fastest compression, 9 the smallest file. libdeflate's 10 to 12 are left out: they cost
// far more time for few bytes (bench/RESULTS.md, "Encoding one frame").
inline constexpr int min_png_level = 0;
inline constexpr int max_png_level = 9;

// Level 1: the fastest level within issue 7's budget of 110 KB a 640x480 frame
// (bench/RESULTS.md, "Encoding one frame").
inline constexpr int default_png_level = 1;

// The bytes of a complete PNG file (signature, IHDR, sRGB, IDAT, IEND) holding `pixels`:
// `height` rows, top row first, each `width * channels` bytes (channels 3: RGB, 4: RGBA with
// straight alpha), successive rows `row_stride_bytes` apart (>= width * channels).
// Throws std::invalid_argument for a width or height below 1, channels other than 3 or 4,
// a stride shorter than a row, or a level outside min_png_level..max_png_level.
// Safe to call from many threads at once; each thread keeps its own compressor and buffer.
std::string encode_png(const std::uint8_t* pixels, int width, int height, int channels,
                       std::ptrdiff_t row_stride_bytes, int level = default_png_level);

// What decode_png makes of a PNG: `height` rows, top row first, each `width * channels`
// values of `bytes_per_value` bytes (1, or 2 for a 16-bit PNG, in this machine's byte
// order), `size_bytes` in all. Channels: 1 grey, 2 grey and alpha, 3 RGB, 4 RGBA, alpha
// straight (as PNG stores it). A palette picture comes out as RGB, or RGBA when it has a
// tRNS chunk; a tRNS chunk on grey or RGB adds the alpha channel; grey of 1, 2 or 4 bits
// comes out as 8-bit, scaled to full range.
struct PngLayout {
  int width = 0, height = 0, channels = 0;
  int bytes_per_value = 1;
  std::size_t size_bytes = 0;
  int decoded_format = 0;  // libspng's spng_format for this layout (png.cpp)
};

// The layout of the PNG `png` holds, of any colour type and depth, read from its header
// and the chunks before the image data (no pixel is decompressed, nothing the size of the
// image allocated: callers check the size first). Throws std::runtime_error "not a PNG
// file" when `png` does not start with PNG's signature, or with libspng's reason when the
// header is damaged.
void png_layout(std::string_view png, PngLayout& layout);

// Decodes that PNG with libspng into `pixels` (layout.size_bytes of them, from
// png_layout, aligned for 16-bit values). Values come out as stored, with no gamma
// applied. Throws std::runtime_error with libspng's reason when the file is damaged.
// libspng, as it decodes kinema's frames several times as fast as OpenImageIO
// (bench/RESULTS.md, "Comparing directories"). Safe to call from many threads.
void decode_png(std::string_view png, const PngLayout& layout, std::uint8_t* pixels);

// What is wrong with the chunks of `png`, whose first bytes are the PNG signature (PNG §5):
// "" when whole chunks with matching CRCs follow it, IHDR first and IEND last; else what is
// wrong ("cut short in chunk IDAT", "chunk IDAT is damaged: its CRC does not match", "it
// does not end with an IEND chunk"). Reads no pixels: the check before handing a file to
// OpenImageIO, whose libpng prints its own "libpng error:" lines on stderr for a damaged
// file (the error handler it installs returns, so libpng's default one prints too).
std::string png_damage(std::string_view png);

}  // namespace kinema
