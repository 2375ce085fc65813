// The encode floor for scripts/bench.sh: the PNGs a render wrote, decoded into memory, then
// encoded again with the same encoder, level and number of threads, with nothing else to do.
// End to end cannot beat this; bench.sh reports the ratio.
//
//   kinema_encode_floor DIR LEVEL THREADS    prints: frames, seconds, frames/s, bytes/frame
#include <OpenImageIO/imageio.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "kinema/image/png.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s DIR LEVEL THREADS\n", argv[0]);
    return 2;
  }
  struct Frame {
    int width = 0, height = 0, channels = 0;
    std::vector<std::uint8_t> pixels;
  };
  std::vector<Frame> frames;
  for (const auto& entry : std::filesystem::directory_iterator(argv[1])) {
    if (entry.path().extension() != ".png") continue;
    auto input = OIIO::ImageInput::open(entry.path().string());
    if (!input) continue;
    Frame f;
    f.width = input->spec().width, f.height = input->spec().height;
    f.channels = input->spec().nchannels;
    f.pixels.resize(std::size_t(f.width) * f.height * f.channels);
    if (input->read_image(0, 0, 0, -1, OIIO::TypeDesc::UINT8, f.pixels.data()))
      frames.push_back(std::move(f));
  }
  if (frames.empty()) {
    std::fprintf(stderr, "%s: no PNG frames\n", argv[1]);
    return 2;
  }
  const int level = std::stoi(argv[2]), threads = std::max(1, std::stoi(argv[3]));
  std::atomic<std::size_t> next{0}, bytes{0};
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      for (std::size_t i; (i = next++) < frames.size();) {
        const Frame& f = frames[i];
        bytes += kinema::encode_png(f.pixels.data(), f.width, f.height, f.channels,
                                    std::ptrdiff_t(f.width) * f.channels, level)
                     .size();
      }
    });
  }
  for (auto& t : pool) t.join();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%zu %.3f %.1f %.0f\n", frames.size(), seconds, double(frames.size()) / seconds,
              double(bytes) / double(frames.size()));
  return 0;
}
