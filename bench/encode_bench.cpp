// One frame's PNG encode (kinema/png.h) at 640x480 and 1280x720, on a frame the renderer
// draws first: frame 250 of the CMU 07_05 walk (../shared), or of data/sample.amc when
// ../shared is absent. OpenImageIO's default PNG writer runs alongside for reference.
//
//   taskset -c 1 build/bench/kinema_encode_bench --benchmark_repetitions=5
//     --benchmark_report_aggregates_only          (one line; taskset: one core)
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>

#include "kinema/image/png.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/oiio/image_oiio.h"
#include "kinema/render/clip_view.h"

namespace {

const std::string source_dir = KINEMA_SOURCE_DIR;
const std::string walk_amc = source_dir + "/../shared/mocap/cmu/07_05-walk.amc";

// The default look, RGB, rendered once per size.
const OIIO::ImageBuf& frame(int width, int height) {
  static std::map<std::pair<int, int>, OIIO::ImageBuf> frames;
  auto [it, inserted] = frames.try_emplace({width, height});
  if (inserted) {
    const bool walk = std::filesystem::exists(walk_amc);
    const kinema::Skeleton skeleton = kinema::read_asf(
        walk ? source_dir + "/../shared/mocap/cmu/07-walk.asf" : source_dir + "/data/sample.asf");
    const kinema::Motion motion =
        kinema::read_amc(walk ? walk_amc : source_dir + "/data/sample.amc", skeleton);
    kinema::render::ClipOptions options;
    options.width = width;
    options.height = height;
    static kinema::render::Renderer renderer;
    const auto view = kinema::render::ClipView::analyse(skeleton, motion, options);
    it->second = kinema::to_image_buf(kinema::render::render_frame(renderer, view, 249));
  }
  return it->second;
}

// Arguments: width, height, level.
void BM_EncodePng(benchmark::State& state) {
  const OIIO::ImageBuf& image = frame(int(state.range(0)), int(state.range(1)));
  const OIIO::ImageSpec& spec = image.spec();
  const auto* pixels = static_cast<const std::uint8_t*>(image.localpixels());
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string png = kinema::encode_png(pixels, spec.width, spec.height, spec.nchannels,
                                               spec.scanline_bytes(), int(state.range(2)));
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["bytes/frame"] = double(bytes);
  state.counters["frames/s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EncodePng)
    ->ArgNames({"width", "height", "level"})
    ->Args({640, 480, kinema::default_png_level})
    ->Args({640, 480, 0})
    ->Args({640, 480, 2})
    ->Args({640, 480, 6})
    ->Args({1280, 720, kinema::default_png_level})
    ->Args({1280, 720, 6})
    ->Unit(benchmark::kMillisecond);

// OpenImageIO's PNG writer with its default settings (what `kinema render` used before),
// into memory. Arguments: width, height.
void BM_EncodeOiioDefault(benchmark::State& state) {
  const OIIO::ImageBuf& image = frame(int(state.range(0)), int(state.range(1)));
  std::size_t bytes = 0;
  for (auto _ : state) {
    std::vector<unsigned char> png;
    OIIO::Filesystem::IOVecOutput proxy(png);
    OIIO::Filesystem::IOProxy* proxy_pointer = &proxy;
    OIIO::ImageSpec spec = image.spec();
    spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy_pointer);
    auto output = OIIO::ImageOutput::create("frame.png");
    if (!output || !output->open("frame.png", spec) ||
        !output->write_image(OIIO::TypeDesc::UINT8, image.localpixels()) || !output->close()) {
      return state.SkipWithError("OpenImageIO could not write the PNG");
    }
    bytes = png.size();
  }
  state.counters["bytes/frame"] = double(bytes);
  state.counters["frames/s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EncodeOiioDefault)
    ->ArgNames({"width", "height"})
    ->Args({640, 480})
    ->Args({1280, 720})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
