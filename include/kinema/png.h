// PNG files in memory, made quickly from rendered frames: 8-bit RGB or RGBA, non-interlaced,
// sRGB. Needs no OpenGL and no OpenImageIO.
//
// Chosen by measurement on kinema's own frames (bench/RESULTS.md, "Encoding one frame"):
// every row with PNG filter None, compressed by libdeflate. Frames are mostly flat background
// and floor, which DEFLATE's LZ77 matches at distance 3 (or 4) already take apart; Sub, Up,
// Paeth and the per-row adaptive choice made the files no smaller (up to 15% larger) and the
// encode slower. At level 1 that is 2.6 ms and 99 KB for a 640x480 CMU walk frame, against
// OpenImageIO's default PNG settings at 20 ms and 92 KB.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace kinema {

// Levels are libdeflate's, which follow zlib's scale: 0 stores the rows uncompressed
// (DEFLATE "stored" blocks: fastest, about width * height * channels bytes), 1 is the
// fastest compression, 9 the smallest file; 6 is zlib's usual default. Measured on the CMU
// walk at 640x480 (ms/frame, KB/frame): 1: 2.6, 99; 2: 3.8, 94; 6: 5.2, 89; 9: 16, 87.
inline constexpr int min_png_level = 0;
inline constexpr int max_png_level = 9;

// Level 1: meets the 110 KB/frame budget at 640x480 with 10% to spare, and each step
// up buys about 5% fewer bytes for at least 45% more time.
inline constexpr int default_png_level = 1;

// The bytes of a complete PNG file (signature, IHDR, sRGB, IDAT, IEND) holding `pixels`:
// `height` rows, top row first, each `width * channels` bytes (channels 3: RGB, 4: RGBA with
// straight alpha), successive rows `row_stride_bytes` apart (>= width * channels).
// Throws std::invalid_argument for sizes outside 1..2^31-1, channels other than 3 or 4, a
// short stride, or a level outside min_png_level..max_png_level.
// Safe to call from many threads at once; each thread keeps its own compressor and buffer.
std::string encode_png(const std::uint8_t* pixels, int width, int height, int channels,
                       std::ptrdiff_t row_stride_bytes, int level = default_png_level);

}  // namespace kinema
