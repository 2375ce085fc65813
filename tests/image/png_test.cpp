// kinema/png.h: every PNG encode_png makes decodes to exactly its pixels in four
// independent readers: OpenImageIO, libpng itself (its classic API, which checks every CRC
// and the zlib checksum), Pillow (Debian's python3-pil under /usr/bin/python3) and libspng
// (kinema's own decode_png, which kinema diff uses).
#include "kinema/image/png.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <csetjmp>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "kinema/oiio/image_oiio.h"
#include "support/test_support.h"

namespace kinema {
namespace {
namespace fs = std::filesystem;

// Tightly packed 8-bit pixels, rows top down.
struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<std::uint8_t> pixels;
  bool operator==(const Image&) const = default;
};

std::string describe(const Image& image) {
  return std::to_string(image.width) + "x" + std::to_string(image.height) + "x" +
         std::to_string(image.channels);
}

std::string encode(const Image& image, int level) {
  return encode_png(image.pixels.data(), image.width, image.height, image.channels,
                    std::ptrdiff_t(image.width) * image.channels, level);
}

// Smooth ramps with a hard edge: the kind of content a frame has.
Image ramps(int width, int height, int channels) {
  Image image{width, height, channels, {}};
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const bool inside = (x - width / 2) * (x - width / 2) + (y - height / 2) * (y - height / 2) <
                          width * height / 8;
      image.pixels.push_back(std::uint8_t(inside ? 30 : x * 255 / width));
      image.pixels.push_back(std::uint8_t(inside ? 90 : y * 255 / height));
      image.pixels.push_back(std::uint8_t((x + y) * 7));
      if (channels == 4) image.pixels.push_back(std::uint8_t(inside ? 255 : (x * y) % 256));
    }
  }
  return image;
}

// Random bytes: incompressible, so DEFLATE falls back to stored blocks.
Image noise(int width, int height, int channels, unsigned seed) {
  Image image{width, height, channels, {}};
  std::mt19937 random(seed);
  image.pixels.resize(std::size_t(width) * height * channels);
  for (auto& value : image.pixels) value = std::uint8_t(random());
  return image;
}

// A real frame from golden/ (the CMU walk, 640x480, labelled), as RGB or with an alpha
// channel that is opaque on the figure and fades out across the floor, as a transparent
// render's would.
Image golden_frame(int channels) {
  const OIIO::ImageBuf buffer =
      read_image(std::string(KINEMA_GOLDEN_DIR) + "/cmu_07_05_walk_follow_640x480_label_f0250.png");
  const int width = buffer.spec().width, height = buffer.spec().height;
  Image image{width, height, channels, {}};
  image.pixels.resize(std::size_t(width) * height * channels);
  buffer.get_pixels(OIIO::ROI(0, width, 0, height, 0, 1, 0, 3), OIIO::TypeDesc::UINT8,
                    image.pixels.data(), channels);
  if (channels == 4) {
    for (std::size_t i = 0; i < image.pixels.size(); i += 4) {
      const int grey = (image.pixels[i] + image.pixels[i + 1] + image.pixels[i + 2]) / 3;
      image.pixels[i + 3] = std::uint8_t(std::clamp(4 * (255 - grey), 0, 255));
    }
  }
  return image;
}

// --- The three decoders ------------------------------------------------------------------

// With oiio:UnassociatedAlpha: OpenImageIO otherwise premultiplies RGBA as it reads.
Image decode_with_oiio(const std::string& path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto input = OIIO::ImageInput::open(path, &config);
  if (!input) throw std::runtime_error("OpenImageIO: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = input->spec();
  Image image{spec.width, spec.height, spec.nchannels, {}};
  image.pixels.resize(std::size_t(spec.width) * spec.height * spec.nchannels);
  if (spec.format != OIIO::TypeDesc::UINT8 ||
      !input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, image.pixels.data())) {
    throw std::runtime_error("OpenImageIO: " + input->geterror());
  }
  if (spec.get_string_attribute("oiio:ColorSpace") != "sRGB") {
    throw std::runtime_error("OpenImageIO does not see sRGB");
  }
  return image;
}

struct MemoryReader {
  const std::string* bytes;
  std::size_t offset = 0;
};

[[noreturn]] void libpng_error(png_structp png, png_const_charp message) {
  *static_cast<std::string*>(png_get_error_ptr(png)) = message;
  png_longjmp(png, 1);
}

// libpng's classic API, reading row by row from memory, with no transformations: what is
// in the file is what comes out. Also insists on the format encode_png promises.
Image decode_with_libpng(const std::string& bytes) {
  std::string error;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, libpng_error, nullptr);
  png_infop info = png_create_info_struct(png);
  MemoryReader reader{&bytes};
  Image image;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("libpng: " + error);
  }
  png_set_read_fn(png, &reader, [](png_structp p, png_bytep out, png_size_t size) {
    auto* r = static_cast<MemoryReader*>(png_get_io_ptr(p));
    if (r->offset + size > r->bytes->size()) png_error(p, "read past the end");
    std::memcpy(out, r->bytes->data() + r->offset, size);
    r->offset += size;
  });
  png_read_info(png, info);
  const int color_type = png_get_color_type(png, info);
  int intent = -1;
  if (png_get_bit_depth(png, info) != 8 ||
      png_get_interlace_type(png, info) != PNG_INTERLACE_NONE ||
      (color_type != PNG_COLOR_TYPE_RGB && color_type != PNG_COLOR_TYPE_RGBA) ||
      !png_get_sRGB(png, info, &intent) || intent != PNG_sRGB_INTENT_PERCEPTUAL) {
    png_error(png, "not 8-bit non-interlaced sRGB RGB or RGBA");
  }
  image.width = int(png_get_image_width(png, info));
  image.height = int(png_get_image_height(png, info));
  image.channels = color_type == PNG_COLOR_TYPE_RGBA ? 4 : 3;
  const std::size_t row_bytes = std::size_t(image.width) * image.channels;
  if (png_get_rowbytes(png, info) != row_bytes) png_error(png, "unexpected row size");
  image.pixels.resize(row_bytes * image.height);
  for (int y = 0; y < image.height; ++y) png_read_row(png, &image.pixels[row_bytes * y], nullptr);
  png_read_end(png, nullptr);  // reads up to IEND, checking the remaining CRCs
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

// kinema's own reader (libspng).
Image decode_with_libspng(const std::string& bytes) {
  PngLayout layout;
  png_layout(bytes, layout);
  Image image{layout.width, layout.height, layout.channels, {}};
  image.pixels.resize(layout.size_bytes);
  decode_png(bytes, layout, image.pixels.data());
  return image;
}

// The filter byte of each row: the IDAT data inflated by zlib (one IDAT chunk, as
// encode_png writes frames of this size).
std::vector<int> row_filters(const std::string& png, const Image& image) {
  const std::size_t idat = png.find("IDAT");
  const auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v = v << 8 | static_cast<unsigned char>(png[at + k]);
    return v;
  };
  const std::size_t row_bytes = std::size_t(image.width) * image.channels + 1;
  std::vector<std::uint8_t> rows(row_bytes * image.height);
  uLongf size = uLongf(rows.size());
  EXPECT_EQ(uncompress(rows.data(), &size, reinterpret_cast<const Bytef*>(png.data() + idat + 4),
                       u32(idat - 4)),
            Z_OK);
  std::vector<int> filters;
  for (int y = 0; y < image.height; ++y) filters.push_back(rows[row_bytes * y]);
  return filters;
}

// Decodes every *.png in `directory` with Pillow in one Python process (starting Python
// per file would cost more than all the encoding): NAME.png gives NAME.pillow, the raw
// bytes, and NAME.pillow.txt, "MODE WIDTH HEIGHT". Fails the test when Pillow cannot run.
void decode_all_with_pillow(const std::string& directory) {
  const std::string script =
      "import glob, sys\n"
      "from PIL import Image\n"
      "for path in glob.glob(sys.argv[1] + '/*.png'):\n"
      "    with Image.open(path) as image:\n"
      "        image.load()\n"
      "        open(path[:-4] + '.pillow', 'wb').write(image.tobytes())\n"
      "        open(path[:-4] + '.pillow.txt', 'w').write('%s %d %d' % (image.mode, "
      "*image.size))\n";
  test::write_text(directory + "/decode.py", script);
  const std::string command = "/usr/bin/python3 '" + directory + "/decode.py' '" + directory +
                              "' 2>'" + directory + "/pillow.err'";
  ASSERT_EQ(std::system(command.c_str()), 0)
      << "Pillow failed (is python3-pil installed? scripts/bootstrap.sh installs it):\n"
      << test::read_text(directory + "/pillow.err");
}

Image read_pillow_output(const std::string& stem) {
  std::istringstream header(test::read_text(stem + ".pillow.txt"));
  std::string mode;
  Image image;
  header >> mode >> image.width >> image.height;
  image.channels = mode == "RGB" ? 3 : mode == "RGBA" ? 4 : 0;
  const std::string bytes = test::read_text(stem + ".pillow");
  image.pixels.assign(bytes.begin(), bytes.end());
  return image;
}

// Writes each (image, PNG) pair into a temporary directory and checks that all three
// readers give back exactly the image.
class Decoders {
 public:
  Decoders() : directory_(test::make_temp_dir()) {}
  ~Decoders() { fs::remove_all(directory_); }

  void add(const std::string& name, const Image& expected, const std::string& png) {
    cases_.push_back({name, expected});
    test::write_text(directory_ + "/" + name + ".png", png);
  }

  void expect_all_decode_exactly() {
    decode_all_with_pillow(directory_);
    for (const auto& [name, expected] : cases_) {
      SCOPED_TRACE(name + " (" + describe(expected) + ")");
      const std::string path = directory_ + "/" + name + ".png";
      try {
        EXPECT_TRUE(decode_with_oiio(path) == expected) << "OpenImageIO decodes other pixels";
        EXPECT_TRUE(decode_with_libpng(test::read_text(path)) == expected)
            << "libpng decodes other pixels";
        EXPECT_TRUE(decode_with_libspng(test::read_text(path)) == expected)
            << "libspng decodes other pixels";
      } catch (const std::exception& e) {
        ADD_FAILURE() << e.what();
      }
      EXPECT_TRUE(read_pillow_output(directory_ + "/" + name) == expected)
          << "Pillow decodes other pixels";
    }
  }

 private:
  std::string directory_;
  std::vector<std::pair<std::string, Image>> cases_;
};

// --- Tests ---------------------------------------------------------------------------------

TEST(EncodePng, SmallAndOddSizesAtEveryLevelDecodeExactly) {
  Decoders decoders;
  const std::pair<int, int> sizes[] = {{1, 1}, {1, 9}, {9, 1}, {3, 5}, {33, 17}, {641, 3}};
  for (int channels : {3, 4}) {
    for (const auto& [width, height] : sizes) {
      for (int level = min_png_level; level <= max_png_level; ++level) {
        const Image image = ramps(width, height, channels);
        decoders.add(describe(image) + "_level" + std::to_string(level), image,
                     encode(image, level));
      }
    }
  }
  decoders.expect_all_decode_exactly();
}

TEST(EncodePng, RealFramesAtEveryLevelDecodeExactly) {
  Decoders decoders;
  for (int channels : {3, 4}) {
    const Image image = golden_frame(channels);
    for (int level = min_png_level; level <= max_png_level; ++level) {
      decoders.add("frame" + std::to_string(channels) + "_level" + std::to_string(level), image,
                   encode(image, level));
    }
  }
  decoders.expect_all_decode_exactly();
}

TEST(EncodePng, NoiseIsStoredAtEveryLevelAndDecodesExactly) {
  Decoders decoders;
  for (int channels : {3, 4}) {
    const Image image = noise(320, 240, channels, 7 + channels);
    const std::size_t filtered_bytes = image.pixels.size() + image.height;  // + filter bytes
    for (int level = min_png_level; level <= max_png_level; ++level) {
      const std::string png = encode(image, level);
      // Stored blocks: 5 bytes per 64 KiB block, plus the chunks; never much larger.
      EXPECT_LT(png.size(), filtered_bytes + filtered_bytes / 1000 + 100) << "level " << level;
      decoders.add("noise" + std::to_string(channels) + "_level" + std::to_string(level), image,
                   png);
    }
  }
  decoders.expect_all_decode_exactly();
}

TEST(EncodePng, LevelZeroStoresAndHigherLevelsCompress) {
  const Image image = golden_frame(3);
  const std::size_t filtered_bytes = image.pixels.size() + image.height;
  EXPECT_GE(encode(image, 0).size(), filtered_bytes);
  EXPECT_LT(encode(image, 1).size(), filtered_bytes / 5);
  EXPECT_LT(encode(image, 9).size(), encode(image, 1).size());
}

// The labelled CMU walk frame, among the largest kind of frame kinema draws, stays near
// issue 7's budget of 110 KB a 640x480 frame (which is the walk's mean, and holds:
// tests/render/render_job_test.cpp, TheWalkAt640x480MeetsTheFrameBudget): igzip's level 1
// gives it 110.9 KB, libdeflate's 101.8 KB.
TEST(EncodePng, DefaultLevelMeetsTheFrameBudget) {
  EXPECT_LE(encode(golden_frame(3), default_png_level).size(), 112'000u);
}

// Level 1 is ISA-L's igzip on rows filtered Sub when kinema is built with ISA-L (png.h);
// every other level, libdeflate's on rows filtered None.
TEST(EncodePng, TheDefaultLevelFiltersSubWithIgzipAndTheOthersNone) {
  const Image image = golden_frame(3);
#ifdef KINEMA_HAVE_ISAL
  const int level_one_filter = 1;
#else
  const int level_one_filter = 0;
#endif
  for (int level = min_png_level; level <= max_png_level; ++level) {
    const std::vector<int> filters = row_filters(encode(image, level), image);
    ASSERT_EQ(filters.size(), std::size_t(image.height));
    EXPECT_EQ(std::count(filters.begin(), filters.end(), level == 1 ? level_one_filter : 0),
              image.height)
        << "level " << level;
  }
}

TEST(EncodePng, RowsAreReadWithTheGivenStride) {
  for (int channels : {3, 4}) {
    const Image image = ramps(37, 11, channels);
    const std::ptrdiff_t row_bytes = 37 * channels, stride = row_bytes + 13;
    std::vector<std::uint8_t> padded(stride * image.height, 0xAB);  // padding must not leak
    for (int y = 0; y < image.height; ++y) {
      std::memcpy(&padded[stride * y], &image.pixels[row_bytes * y], row_bytes);
    }
    const std::string png = encode_png(padded.data(), 37, 11, channels, stride, 1);
    EXPECT_EQ(png, encode(image, 1));
    EXPECT_TRUE(decode_with_libpng(png) == image);
  }
}

// The comparisons above can fail: a byte changed in the pixels is seen, and a byte changed
// in the file is rejected by libpng (CRC) and OpenImageIO.
TEST(EncodePng, TheChecksDetectAChangedByte) {
  const Image image = golden_frame(3);
  const std::string png = encode(image, default_png_level);
  Image changed = image;
  changed.pixels[changed.pixels.size() / 2] ^= 1;
  EXPECT_FALSE(decode_with_libpng(png) == changed);

  std::string corrupt = png;
  corrupt[corrupt.size() / 2] ^= 0x10;  // inside the IDAT data
  EXPECT_THROW(decode_with_libpng(corrupt), std::runtime_error);
  const std::string directory = test::make_temp_dir();
  test::write_text(directory + "/corrupt.png", corrupt);
  bool oiio_rejected = false;
  try {
    oiio_rejected = !(decode_with_oiio(directory + "/corrupt.png") == image);
  } catch (const std::exception&) {
    oiio_rejected = true;
  }
  fs::remove_all(directory);
  EXPECT_TRUE(oiio_rejected);
}

TEST(EncodePng, ThreadsEncodeIndependently) {
  const Image a = golden_frame(3), b = noise(200, 100, 4, 1);
  const std::string expected_a = encode(a, 1), expected_b = encode(b, 6);
  std::vector<std::thread> threads;
  std::atomic<int> mismatches = 0;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 5; ++i) {
        if (t % 2 ? encode(a, 1) != expected_a : encode(b, 6) != expected_b) ++mismatches;
      }
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(mismatches, 0);
}

// Leaves `value` in every 16-bit word of the stack below the caller, where the next call's
// locals will be.
[[gnu::noinline]] void dirty_the_stack(std::uint16_t value) {
  volatile std::uint16_t junk[128 * 1024];
  for (std::size_t i = 0; i < sizeof junk / sizeof junk[0]; ++i) junk[i] = value;
}

// The bytes depend on the picture alone, not on what the thread encoded before it nor on
// what its stack held: the --jobs outputs and the backends' goldens are compared as bytes.
TEST(EncodePng, TheBytesDependOnThePictureAlone) {
  const Image a = golden_frame(3), b = ramps(640, 480, 3), c = noise(320, 240, 3, 2);
  const std::string first = encode(a, 1);
  for (const Image* other : {&b, &c, &b}) {
    encode(*other, 1);
    EXPECT_TRUE(encode(a, 1) == first);
  }
  // 9: a window of 2^9 bytes, were igzip's hist_bits (which its stateless init leaves as
  // it finds it) taken from the stack.
  for (std::uint16_t value : {0x0000, 0x0009, 0xA5A5}) {
    std::string in_thread;
    std::thread([&] {
      dirty_the_stack(value);
      in_thread = encode(a, 1);
    }).join();
    EXPECT_TRUE(in_thread == first) << "stack words " << value;
  }
}

TEST(EncodePng, RejectsWhatItCannotWrite) {
  const std::uint8_t pixels[64] = {};
  EXPECT_THROW(encode_png(pixels, 0, 1, 3, 3, 1), std::invalid_argument);
  EXPECT_THROW(encode_png(pixels, 1, 0, 3, 3, 1), std::invalid_argument);
  EXPECT_THROW(encode_png(pixels, 1, 1, 2, 2, 1), std::invalid_argument);
  EXPECT_THROW(encode_png(pixels, 2, 2, 3, 5, 1), std::invalid_argument);  // stride < 6
  EXPECT_THROW(encode_png(pixels, 1, 1, 3, 3, -1), std::invalid_argument);
  EXPECT_THROW(encode_png(pixels, 1, 1, 3, 3, 10), std::invalid_argument);
}

}  // namespace
}  // namespace kinema
