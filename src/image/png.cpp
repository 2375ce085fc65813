#include "kinema/image/png.h"

#include <libdeflate.h>
#include <spng.h>
#ifdef KINEMA_HAVE_ISAL
#include <isa-l/igzip_lib.h>
#endif

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

namespace kinema {
namespace {

// What each thread keeps between frames. A fresh buffer of megabytes costs page faults on
// every use (glibc serves blocks that large by mmap and unmaps them on free), and
// libdeflate's compressors are not thread-safe, hence one set per thread (bench/RESULTS.md,
// "Encoding one frame"). The buffers stay as large as the largest frame the thread has
// encoded: its rows with their filter bytes, and libdeflate's bound on them compressed.
struct Scratch {
  std::vector<std::uint8_t> rows;        // each row: its filter byte, then the filtered pixels
  std::vector<std::uint8_t> compressed;  // the zlib stream that becomes the IDAT data
  std::array<libdeflate_compressor*, max_png_level + 1> compressors{};
#ifdef KINEMA_HAVE_ISAL
  std::vector<std::uint8_t> isal_level_buffer;  // igzip's hash tables for level 1
#endif

  Scratch() = default;
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  ~Scratch() {
    for (libdeflate_compressor* c : compressors) libdeflate_free_compressor(c);
  }

  libdeflate_compressor* compressor(int level) {
    if (!compressors[level]) {
      compressors[level] = libdeflate_alloc_compressor(level);
      if (!compressors[level]) throw std::bad_alloc();
    }
    return compressors[level];
  }
};

void append_u32(std::string& out, std::uint32_t value) {
  const char bytes[4] = {char(value >> 24), char(value >> 16), char(value >> 8), char(value)};
  out.append(bytes, 4);
}

// One chunk: length, type, data, and the CRC-32 of type and data (PNG spec, section 5.3).
void append_chunk(std::string& out, const char (&type)[5], const std::uint8_t* data,
                  std::size_t size) {
  append_u32(out, std::uint32_t(size));
  const std::size_t start = out.size();
  out.append(type, 4);
  if (size > 0) out.append(reinterpret_cast<const char*>(data), size);
  append_u32(out, libdeflate_crc32(0, out.data() + start, size + 4));
}

// Filter None on every row: what libdeflate compresses best for the time (png.h).
void copy_rows(Scratch& scratch, const std::uint8_t* pixels, int height, std::size_t row_bytes,
               std::ptrdiff_t row_stride_bytes) {
  scratch.rows.resize(std::size_t(height) * (1 + row_bytes));
  for (int y = 0; y < height; ++y) {
    std::uint8_t* row = scratch.rows.data() + std::size_t(y) * (1 + row_bytes);
    row[0] = 0;
    std::memcpy(row + 1, pixels + std::ptrdiff_t(y) * row_stride_bytes, row_bytes);
  }
}

std::size_t libdeflate_rows(Scratch& scratch, int level) {
  libdeflate_compressor* compressor = scratch.compressor(level);
  scratch.compressed.resize(libdeflate_zlib_compress_bound(compressor, scratch.rows.size()));
  const std::size_t compressed_size =
      libdeflate_zlib_compress(compressor, scratch.rows.data(), scratch.rows.size(),
                               scratch.compressed.data(), scratch.compressed.size());
  if (compressed_size == 0) throw std::logic_error("libdeflate: output exceeded its own bound");
  return compressed_size;
}

#ifdef KINEMA_HAVE_ISAL
// Filter Sub on every row (each byte less the same channel's byte one pixel to the left):
// igzip's level 1 matches little of a None row's runs, and Sub turns flat runs into zeros.
void sub_rows(Scratch& scratch, const std::uint8_t* pixels, int height, int channels,
              std::size_t row_bytes, std::ptrdiff_t row_stride_bytes) {
  scratch.rows.resize(std::size_t(height) * (1 + row_bytes));
  for (int y = 0; y < height; ++y) {
    std::uint8_t* row = scratch.rows.data() + std::size_t(y) * (1 + row_bytes);
    const std::uint8_t* in = pixels + std::ptrdiff_t(y) * row_stride_bytes;
    row[0] = 1;
    std::memcpy(row + 1, in, std::size_t(channels));
    for (std::size_t i = channels; i < row_bytes; ++i)
      row[1 + i] = std::uint8_t(in[i] - in[i - channels]);
  }
}

// igzip level 1 in one call; 0 when its output would not fit (then libdeflate stores it).
std::size_t isal_rows(Scratch& scratch) {
  scratch.isal_level_buffer.resize(ISAL_DEF_LVL1_DEFAULT);
  scratch.compressed.resize(scratch.rows.size() + scratch.rows.size() / 16 + 1024);
  // Zeroed whole: isal_deflate_stateless_init leaves hist_bits as it finds it, and a value
  // of 1 to 15 from the stack shrank the window and changed the bytes (the backends' byte
  // test failed so once; EncodePng.TheBytesDependOnThePictureAlone).
  isal_zstream stream{};
  isal_deflate_stateless_init(&stream);
  stream.level = 1;
  stream.level_buf = scratch.isal_level_buffer.data();
  stream.level_buf_size = std::uint32_t(scratch.isal_level_buffer.size());
  stream.gzip_flag = IGZIP_ZLIB;
  stream.end_of_stream = 1;
  stream.next_in = scratch.rows.data();
  stream.avail_in = std::uint32_t(scratch.rows.size());
  stream.next_out = scratch.compressed.data();
  stream.avail_out = std::uint32_t(scratch.compressed.size());
  return isal_deflate_stateless(&stream) == COMP_OK ? stream.total_out : 0;
}
#endif

// The rows of the PNG, filtered and compressed into scratch.compressed; returns its size.
// Level 1 is igzip's when kinema was built with ISA-L (png.h); an input of 4 GB or more,
// or one igzip cannot fit in its buffer, goes to libdeflate.
std::size_t compress_rows(Scratch& scratch, const std::uint8_t* pixels, int width, int height,
                          int channels, std::ptrdiff_t row_stride_bytes, int level) {
  const std::size_t row_bytes = std::size_t(width) * channels;
#ifdef KINEMA_HAVE_ISAL
  const std::size_t input = std::size_t(height) * (1 + row_bytes);
  if (level == 1 && input < std::numeric_limits<std::uint32_t>::max() / 2) {
    sub_rows(scratch, pixels, height, channels, row_bytes, row_stride_bytes);
    if (const std::size_t size = isal_rows(scratch)) return size;
  }
#endif
  copy_rows(scratch, pixels, height, row_bytes, row_stride_bytes);
  return libdeflate_rows(scratch, level);
}

}  // namespace

std::string encode_png(const std::uint8_t* pixels, int width, int height, int channels,
                       std::ptrdiff_t row_stride_bytes, int level) {
  if (width < 1 || height < 1) throw std::invalid_argument("PNG width and height must be >= 1");
  if (channels != 3 && channels != 4) throw std::invalid_argument("PNG channels must be 3 or 4");
  const std::size_t row_bytes = std::size_t(width) * channels;
  if (row_stride_bytes < std::ptrdiff_t(row_bytes)) {
    throw std::invalid_argument("PNG row stride must be at least width * channels bytes");
  }
  if (level < min_png_level || level > max_png_level) {
    throw std::invalid_argument("PNG level must be 0 to 9");
  }

  thread_local Scratch scratch;
  const std::size_t compressed_size =
      compress_rows(scratch, pixels, width, height, channels, row_stride_bytes, level);

  // A chunk holds at most 2^31 - 1 bytes; only a picture of gigabytes needs more than one.
  constexpr std::size_t max_chunk = std::numeric_limits<std::int32_t>::max();
  std::string png;
  png.reserve(8 + 25 + 13 + compressed_size + 12 * (1 + compressed_size / max_chunk) + 12);
  png.append("\x89PNG\r\n\x1a\n", 8);
  std::uint8_t header[13] = {};
  for (int i = 0; i < 4; ++i) {
    header[i] = std::uint8_t(std::uint32_t(width) >> (24 - 8 * i));
    header[4 + i] = std::uint8_t(std::uint32_t(height) >> (24 - 8 * i));
  }
  header[8] = 8;                      // bits per channel
  header[9] = channels == 4 ? 6 : 2;  // colour type: 6 RGBA, 2 RGB
  // header[10..12]: deflate compression, adaptive filtering (method 0), no interlace.
  append_chunk(png, "IHDR", header, sizeof header);
  // The renderer's framebuffer encodes to sRGB; rendering intent 0 (perceptual).
  const std::uint8_t intent = 0;
  append_chunk(png, "sRGB", &intent, 1);
  for (std::size_t offset = 0; offset < compressed_size; offset += max_chunk) {
    append_chunk(png, "IDAT", scratch.compressed.data() + offset,
                 std::min(max_chunk, compressed_size - offset));
  }
  append_chunk(png, "IEND", nullptr, 0);
  return png;
}

namespace {

using SpngContext = std::unique_ptr<spng_ctx, void (*)(spng_ctx*)>;

void check_spng(int error) {
  if (error) throw std::runtime_error(std::string("PNG: ") + spng_strerror(error));
}

SpngContext open_png(std::string_view png) {
  if (!png.starts_with("\x89PNG\r\n\x1a\n")) throw std::runtime_error("not a PNG file");
  SpngContext context(spng_ctx_new(0), spng_ctx_free);
  if (!context) throw std::bad_alloc();
  // PNG's own limit on a side (2^31 - 1): the callers bound the pixels from the header
  // (image.h, max_compared_pixels) before anything the size of the image is allocated.
  check_spng(spng_set_image_limits(context.get(), 0x7FFFFFFFu, 0x7FFFFFFFu));
  check_spng(spng_set_png_buffer(context.get(), png.data(), png.size()));
  return context;
}

}  // namespace

void png_layout(std::string_view png, PngLayout& layout) {
  const SpngContext context = open_png(png);
  spng_ihdr header{};
  check_spng(spng_get_ihdr(context.get(), &header));
  spng_trns trns{};
  const int trns_error = spng_get_trns(context.get(), &trns);
  if (trns_error != 0 && trns_error != SPNG_ECHUNKAVAIL) check_spng(trns_error);
  const bool transparency = trns_error == 0;
  const bool sixteen = header.bit_depth == 16;
  // SPNG_FMT_PNG: the file's own samples, 16-bit ones in host order (libspng's convention).
  struct Choice {
    int channels;
    spng_format format;
  } choice{};
  switch (header.color_type) {
    case SPNG_COLOR_TYPE_GRAYSCALE:
      choice = transparency ? Choice{2, sixteen ? SPNG_FMT_GA16 : SPNG_FMT_GA8}
                            : Choice{1, sixteen ? SPNG_FMT_PNG : SPNG_FMT_G8};
      break;
    case SPNG_COLOR_TYPE_TRUECOLOR:
      choice = transparency ? Choice{4, sixteen ? SPNG_FMT_RGBA16 : SPNG_FMT_RGBA8}
                            : Choice{3, sixteen ? SPNG_FMT_PNG : SPNG_FMT_RGB8};
      break;
    case SPNG_COLOR_TYPE_INDEXED:
      choice = transparency ? Choice{4, SPNG_FMT_RGBA8} : Choice{3, SPNG_FMT_RGB8};
      break;
    case SPNG_COLOR_TYPE_GRAYSCALE_ALPHA:
      choice = {2, SPNG_FMT_PNG};  // the file's own grey and alpha pairs
      break;
    default:  // TRUECOLOR_ALPHA: spng_get_ihdr refuses any other colour type
      choice = {4, sixteen ? SPNG_FMT_RGBA16 : SPNG_FMT_RGBA8};
      break;
  }
  std::size_t size = 0;
  check_spng(spng_decoded_image_size(context.get(), choice.format, &size));
  layout = {int(header.width), int(header.height), choice.channels, sixteen ? 2 : 1, size,
            int(choice.format)};
}

void decode_png(std::string_view png, const PngLayout& layout, std::uint8_t* pixels) {
  const SpngContext context = open_png(png);
  // SPNG_DECODE_TRNS: a tRNS chunk becomes the alpha channel png_layout counted.
  check_spng(spng_decode_image(context.get(), pixels, layout.size_bytes, layout.decoded_format,
                               SPNG_DECODE_TRNS));
}

std::string png_damage(std::string_view png) {
  const auto u32 = [&](std::size_t at) {
    const auto b = [&](std::size_t k) {
      return std::uint32_t(static_cast<unsigned char>(png[at + k]));
    };
    return b(0) << 24 | b(1) << 16 | b(2) << 8 | b(3);
  };
  // A chunk's type for the message: four letters, or nothing when it holds other bytes.
  const auto name = [&](std::size_t at) {
    const std::string_view type = at < png.size() ? png.substr(at, 4) : std::string_view();
    const bool letters = type.size() == 4 && std::all_of(type.begin(), type.end(), [](char c) {
                           return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
                         });
    return letters ? "chunk " + std::string(type) : std::string("a chunk");
  };
  std::size_t at = 8;  // after the signature
  std::string_view last;
  while (at < png.size()) {
    if (png.size() - at < 12) return "cut short in " + name(at + 4);
    const std::uint64_t length = u32(at);
    if (length > 0x7FFFFFFF) return name(at + 4) + " is damaged: its length is over 2^31 - 1";
    if (png.size() - at - 12 < length) return "cut short in " + name(at + 4);
    const std::string_view type_and_data = png.substr(at + 4, 4 + std::size_t(length));
    const std::uint32_t crc =
        std::uint32_t(libdeflate_crc32(0, type_and_data.data(), type_and_data.size()));
    if (crc != u32(at + 8 + std::size_t(length)))
      return name(at + 4) + " is damaged: its CRC does not match";
    if (at == 8 && type_and_data.substr(0, 4) != "IHDR")
      return "it does not begin with an IHDR chunk";
    last = type_and_data.substr(0, 4);
    at += 12 + std::size_t(length);
    if (last == "IEND") break;
  }
  if (last != "IEND")
    return at <= 8 ? "it holds nothing but the signature" : "it does not end with an IEND chunk";
  return "";
}

}  // namespace kinema
