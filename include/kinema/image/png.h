// PNG files in memory, made quickly from rendered frames: 8-bit RGB or RGBA, non-interlaced,
// sRGB; and read back quickly for comparisons. Needs no OpenGL and no OpenImageIO.
//
// Chosen by measurement on kinema's own frames (bench/RESULTS.md, "Encoding one frame"):
// every row with PNG filter None, compressed by libdeflate. Frames are mostly flat background
// and floor, which DEFLATE's LZ77 already takes apart with matches 3 or 4 bytes back. At
// level 1 on the CMU walk at 640x480, None gives 99 KB in 2.5 ms; Sub 98 KB but 3.8 ms (the
// compressor finds more, shorter matches); Up 114 KB, Paeth 104 KB, and the per-row
// adaptive choice (minimum sum of absolute differences) 101 KB in 6.1 ms. OpenImageIO's
// default settings took 21 ms for 92 KB; ISA-L's igzip, the fastest (1.0 ms), could not get
// below 106 KB at any level or filter, too close to the 110 KB budget.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace kinema {

// Levels are libdeflate's, which follow zlib's scale: 0 stores the rows uncompressed
// (DEFLATE "stored" blocks: fastest, about width * height * channels bytes), 1 is the
// fastest compression, 9 the smallest file. (libdeflate's 10 to 12 are left out: its 12
// took 90 times as long as 1 for 17% fewer bytes.) On the CMU walk at 640x480 (ms/frame,
// KB/frame): 0: 0.4, 922; 1: 2.5, 99; 2: 3.1, 94; 4: 3.4, 92; 6: 4.3, 89; 9: 15, 87.
inline constexpr int min_png_level = 0;
inline constexpr int max_png_level = 9;

// Level 1: within the 110 KB/frame budget at 640x480 with 10% to spare (101 KB with the
// label); level 2 saves another 5% of the bytes for 28% more time.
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
// Chosen by measurement on kinema's frames (bench/RESULTS.md, "Comparing directories"):
// 1.4 ms per 640x480 frame against OpenImageIO's 4.9 ms. Safe to call from many threads.
void decode_png(std::string_view png, const PngLayout& layout, std::uint8_t* pixels);

// What is wrong with the chunks of `png`, whose first bytes are the PNG signature (PNG §5):
// "" when whole chunks with matching CRCs follow it, IHDR first and IEND last; else what is
// wrong ("cut short in chunk IDAT", "chunk IDAT is damaged: its CRC does not match", "it
// does not end with an IEND chunk"). Reads no pixels: the check before handing a file to
// OpenImageIO, whose libpng prints its own "libpng error:" lines on stderr for a damaged
// file (the error handler it installs returns, so libpng's default one prints too).
std::string png_damage(std::string_view png);

}  // namespace kinema
