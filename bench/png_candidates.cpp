// The measurement behind kinema/png.h: candidate PNG encoders on kinema's own frames, by
// CPU time per frame (median, this thread only) and bytes per frame. Each candidate is a
// deflate library, a PNG row filter and a level; OpenImageIO and libspng write whole PNGs
// their own way. Frames are read from PNG files rendered beforehand, e.g.
//
//   build/kinema render 07-walk.asf 07_05-walk.amc --frames 1:517:20 -o /tmp/frames/f_%05d.png
//   taskset -c 1 build/bench/png_candidates --reps 5 /tmp/frames
//
// Options: --rgba (read frames as RGBA), --reps N (passes over all frames, default 3),
// --only 'TEXT|TEXT' (candidates whose "library filter level" contains one of the texts).
// Prints a Markdown table. Repetitions go round-robin over the candidates, so that they
// share the machine's noise.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <isa-l/igzip_lib.h>
#include <libdeflate.h>
#include <malloc.h>
#include <spng.h>
#include <time.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

struct Frame {
  int width = 0, height = 0, channels = 0;
  Bytes pixels;  // tightly packed rows, top down
};

// --- PNG row filters (PNG spec, section 9) -------------------------------------------------

enum Filter { kNone, kSub, kUp, kAverage, kPaeth, kAdaptive };
const char* const filter_names[] = {"None", "Sub", "Up", "Average", "Paeth", "adaptive (MSAD)"};

std::uint8_t paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return std::uint8_t(pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
}

// One loop per type, so that the compiler vectorises the simple ones.
void filter_row(int type, const std::uint8_t* row, const std::uint8_t* above, int n, int bpp,
                std::uint8_t* out) {
  switch (type) {
    case kNone:
      std::memcpy(out, row, n);
      break;
    case kSub:
      for (int i = 0; i < bpp; ++i) out[i] = row[i];
      for (int i = bpp; i < n; ++i) out[i] = row[i] - row[i - bpp];
      break;
    case kUp:
      for (int i = 0; i < n; ++i) out[i] = row[i] - above[i];
      break;
    case kAverage:
      for (int i = 0; i < bpp; ++i) out[i] = row[i] - (above[i] >> 1);
      for (int i = bpp; i < n; ++i) out[i] = row[i] - ((row[i - bpp] + above[i]) >> 1);
      break;
    default:
      for (int i = 0; i < bpp; ++i) out[i] = row[i] - above[i];
      for (int i = bpp; i < n; ++i) out[i] = row[i] - paeth(row[i - bpp], above[i], above[i - bpp]);
  }
}

// The filtered image: each row its filter type byte, then its filtered bytes. kAdaptive picks
// per row the type with the minimum sum of absolute differences (as signed bytes), libpng's
// heuristic.
Bytes filter_image(const Frame& f, int filter) {
  const int n = f.width * f.channels;
  Bytes out(std::size_t(f.height) * (n + 1)), trial(n), zeros(n, 0);
  for (int y = 0; y < f.height; ++y) {
    const std::uint8_t* row = f.pixels.data() + std::size_t(y) * n;
    const std::uint8_t* above = y ? row - n : zeros.data();
    std::uint8_t* o = out.data() + std::size_t(y) * (n + 1);
    if (filter != kAdaptive) {
      o[0] = std::uint8_t(filter);
      filter_row(filter, row, above, n, f.channels, o + 1);
      continue;
    }
    long best = -1;
    for (int type = kNone; type <= kPaeth; ++type) {
      filter_row(type, row, above, n, f.channels, trial.data());
      long sum = 0;
      for (int i = 0; i < n; ++i) sum += std::abs(int(std::int8_t(trial[i])));
      if (best < 0 || sum < best) {
        best = sum;
        o[0] = std::uint8_t(type);
        std::memcpy(o + 1, trial.data(), n);
      }
    }
  }
  return out;
}

// --- PNG chunks around a zlib stream --------------------------------------------------------

void put_u32(Bytes& b, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) b.push_back(std::uint8_t(v >> shift));
}

void put_chunk(Bytes& png, const char* type, const std::uint8_t* data, std::size_t n) {
  put_u32(png, std::uint32_t(n));
  const std::size_t start = png.size();
  png.insert(png.end(), type, type + 4);
  if (n) png.insert(png.end(), data, data + n);
  put_u32(png, std::uint32_t(crc32(0, png.data() + start, uInt(n + 4))));
}

Bytes png_file(const Frame& f, const Bytes& zlib_stream) {
  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Bytes header;
  put_u32(header, f.width);
  put_u32(header, f.height);
  header.insert(header.end(), {8, std::uint8_t(f.channels == 4 ? 6 : 2), 0, 0, 0});
  put_chunk(png, "IHDR", header.data(), header.size());
  const std::uint8_t srgb_intent = 0;
  put_chunk(png, "sRGB", &srgb_intent, 1);
  put_chunk(png, "IDAT", zlib_stream.data(), zlib_stream.size());
  put_chunk(png, "IEND", nullptr, 0);
  return png;
}

// --- Deflate libraries, each making a zlib stream ------------------------------------------

using Compressor = std::function<Bytes(const Bytes&)>;

Compressor zlib_stream(int level) {
  return [=](const Bytes& in) {
    uLongf size = compressBound(uLong(in.size()));
    Bytes out(size);
    if (compress2(out.data(), &size, in.data(), uLong(in.size()), level) != Z_OK) std::abort();
    out.resize(size);
    return out;
  };
}

Compressor libdeflate_stream(int level) {
  std::shared_ptr<libdeflate_compressor> c(libdeflate_alloc_compressor(level),
                                           libdeflate_free_compressor);
  return [=](const Bytes& in) {
    Bytes out(libdeflate_zlib_compress_bound(c.get(), in.size()));
    out.resize(libdeflate_zlib_compress(c.get(), in.data(), in.size(), out.data(), out.size()));
    return out;
  };
}

Compressor isal_stream(int level) {
  const std::size_t level_buffer_sizes[] = {ISAL_DEF_LVL0_DEFAULT, ISAL_DEF_LVL1_DEFAULT,
                                            ISAL_DEF_LVL2_DEFAULT, ISAL_DEF_LVL3_DEFAULT};
  auto level_buffer = std::make_shared<Bytes>(level_buffer_sizes[level]);
  return [=](const Bytes& in) {
    isal_zstream s;
    isal_deflate_stateless_init(&s);
    s.level = level;
    s.level_buf = level_buffer->data();
    s.level_buf_size = std::uint32_t(level_buffer->size());
    s.gzip_flag = IGZIP_ZLIB;
    s.end_of_stream = 1;
    Bytes out(in.size() + in.size() / 8 + 1024);
    s.next_in = const_cast<std::uint8_t*>(in.data());
    s.avail_in = std::uint32_t(in.size());
    s.next_out = out.data();
    s.avail_out = std::uint32_t(out.size());
    if (isal_deflate_stateless(&s) != COMP_OK) std::abort();
    out.resize(s.total_out);
    return out;
  };
}

// --- Candidates ----------------------------------------------------------------------------

struct Candidate {
  std::string library, filter, level;
  std::function<Bytes(const Frame&)> encode;
  std::string name() const { return library + " " + filter + " " + level; }
};

Candidate filtered(const std::string& library, int filter, int level, Compressor compress) {
  return {library, filter_names[filter], std::to_string(level),
          [=](const Frame& f) { return png_file(f, compress(filter_image(f, filter))); }};
}

Candidate libspng(int level, int filter_choice, const std::string& filter) {
  return {"libspng 0.7.3 (zlib)", filter, std::to_string(level), [=](const Frame& f) {
            spng_ctx* ctx = spng_ctx_new(SPNG_CTX_ENCODER);
            spng_set_option(ctx, SPNG_ENCODE_TO_BUFFER, 1);
            spng_set_option(ctx, SPNG_IMG_COMPRESSION_LEVEL, level);
            spng_set_option(ctx, SPNG_FILTER_CHOICE, filter_choice);
            spng_ihdr ihdr{};
            ihdr.width = std::uint32_t(f.width);
            ihdr.height = std::uint32_t(f.height);
            ihdr.bit_depth = 8;
            ihdr.color_type =
                f.channels == 4 ? SPNG_COLOR_TYPE_TRUECOLOR_ALPHA : SPNG_COLOR_TYPE_TRUECOLOR;
            spng_set_ihdr(ctx, &ihdr);
            if (spng_encode_image(ctx, f.pixels.data(), f.pixels.size(), SPNG_FMT_PNG,
                                  SPNG_ENCODE_FINALIZE)) {
              std::abort();
            }
            std::size_t size = 0;
            int error = 0;
            auto* png = static_cast<std::uint8_t*>(spng_get_png_buffer(ctx, &size, &error));
            Bytes out(png, png + size);
            std::free(png);
            spng_ctx_free(ctx);
            return out;
          }};
}

// OpenImageIO's PNG writer (libpng inside) into memory. level or filter -1: its default.
// filter is libpng's PNG_FILTER_* mask.
Candidate openimageio(int level, int filter, const std::string& filter_name) {
  return {"OpenImageIO 2.4 (libpng)", filter_name, level < 0 ? "default" : std::to_string(level),
          [=](const Frame& f) {
            std::vector<unsigned char> out;
            OIIO::Filesystem::IOVecOutput proxy(out);
            OIIO::Filesystem::IOProxy* proxy_pointer = &proxy;
            OIIO::ImageSpec spec(f.width, f.height, f.channels, OIIO::TypeDesc::UINT8);
            if (level >= 0) spec.attribute("png:compressionLevel", level);
            if (filter >= 0) spec.attribute("png:filter", filter);
            spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy_pointer);
            auto output = OIIO::ImageOutput::create("frame.png");
            if (!output->open("frame.png", spec) ||
                !output->write_image(OIIO::TypeDesc::UINT8, f.pixels.data()) || !output->close()) {
              std::abort();
            }
            return Bytes(out.begin(), out.end());
          }};
}

std::vector<Candidate> all_candidates() {
  std::vector<Candidate> cs;
  cs.push_back(openimageio(-1, -1, "libpng's choice"));
  for (int level : {1, 3}) {
    cs.push_back(openimageio(level, 0x08, "None"));  // PNG_FILTER_NONE
    cs.push_back(openimageio(level, 0x20, "Up"));    // PNG_FILTER_UP
  }
  for (int level : {1, 3, 6}) {
    cs.push_back(libspng(level, SPNG_FILTER_CHOICE_UP, "Up"));
    cs.push_back(libspng(level, SPNG_FILTER_CHOICE_ALL, "adaptive (libspng)"));
  }
  for (int filter : {kNone, kSub, kUp, kPaeth, kAdaptive}) {
    for (int level : {1, 2, 3, 6})
      cs.push_back(filtered("zlib 1.2.13", filter, level, zlib_stream(level)));
    for (int level : {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}) {
      cs.push_back(filtered("libdeflate 1.14", filter, level, libdeflate_stream(level)));
    }
    for (int level : {0, 1, 2, 3})
      cs.push_back(filtered("ISA-L igzip 2.30", filter, level, isal_stream(level)));
  }
  return cs;
}

double thread_cpu_ms() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

std::vector<Frame> read_frames(const std::string& directory, int channels) {
  std::vector<fs::path> paths;
  for (const auto& entry : fs::directory_iterator(directory)) {
    if (entry.path().extension() == ".png") paths.push_back(entry.path());
  }
  std::sort(paths.begin(), paths.end());
  std::vector<Frame> frames;
  for (const auto& path : paths) {
    auto input = OIIO::ImageInput::open(path.string());
    if (!input) throw std::runtime_error(path.string() + ": " + OIIO::geterror());
    Frame f{input->spec().width, input->spec().height, channels, {}};
    f.pixels.resize(std::size_t(f.width) * f.height * channels);
    input->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, f.pixels.data());
    frames.push_back(std::move(f));
  }
  return frames;
}

}  // namespace

int main(int argc, char** argv) {
  // Fresh megabyte buffers from mmap fault in every page again, about 4 ms per MB on this
  // machine: without these two lines, level 0 measures 12.9 ms instead of 0.45 ms.
  // kinema's encoder keeps its buffers; serving every candidate's allocations from the
  // warm heap measures the encoders rather than the kernel.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);

  int channels = 3, reps = 3;
  std::vector<std::string> only;
  std::vector<Frame> frames;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--rgba") {
      channels = 4;
    } else if (arg == "--reps" && a + 1 < argc) {
      reps = std::atoi(argv[++a]);
    } else if (arg == "--only" && a + 1 < argc) {
      const std::string list = argv[++a];
      for (std::size_t start = 0, bar; start <= list.size(); start = bar + 1) {
        bar = std::min(list.find('|', start), list.size());
        only.push_back(list.substr(start, bar - start));
      }
    } else {
      for (Frame& f : read_frames(arg, channels)) frames.push_back(std::move(f));
    }
  }
  if (frames.empty()) {
    std::fprintf(stderr, "usage: png_candidates [--rgba] [--reps N] [--only 'A|B'] DIR...\n");
    return 2;
  }
  std::vector<Candidate> candidates;
  for (Candidate& c : all_candidates()) {
    const bool wanted = only.empty() || std::any_of(only.begin(), only.end(), [&](auto& o) {
                          return c.name().find(o) != std::string::npos;
                        });
    if (wanted) candidates.push_back(std::move(c));
  }
  std::printf("%zu frames, %dx%d, %d channels, %d passes\n\n", frames.size(), frames[0].width,
              frames[0].height, channels, reps);

  std::vector<std::vector<double>> ms(candidates.size());
  std::vector<double> total_bytes(candidates.size()), max_bytes(candidates.size());
  for (int r = 0; r < reps; ++r) {
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      for (const Frame& f : frames) {
        const double start = thread_cpu_ms();
        const Bytes png = candidates[k].encode(f);
        ms[k].push_back(thread_cpu_ms() - start);
        if (r == 0) {
          total_bytes[k] += double(png.size());
          max_bytes[k] = std::max(max_bytes[k], double(png.size()));
        }
      }
    }
  }
  std::printf("| library | filter | level | ms/frame (median) | KB/frame (mean) | KB (max) |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    std::vector<double>& m = ms[k];
    std::nth_element(m.begin(), m.begin() + m.size() / 2, m.end());
    std::printf("| %s | %s | %s | %.2f | %.1f | %.1f |\n", candidates[k].library.c_str(),
                candidates[k].filter.c_str(), candidates[k].level.c_str(), m[m.size() / 2],
                total_bytes[k] / double(frames.size()) / 1000, max_bytes[k] / 1000);
  }
}
