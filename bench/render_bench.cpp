// One frame's render, without encoding: the CMU walk (when ../shared is present) and the
// sample, at 640x480 and 1280x720, default look (follow camera, ground, shadow).
//
//   build/bench/kinema_render_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
//
// "Time" is wall time and "CPU" the whole process's CPU time (llvmpipe rasterises on its
// own threads, LP_NUM_THREADS), both per frame. Each iteration draws the next frame of
// the clip, as `kinema render` does, so the figure's pose and the camera change.
//   render_frame:   ClipView::scene + Renderer::render + the Image (what the CLI encodes)
//   renderer:       Renderer::render of a prepared Scene into reused Pixels
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>

#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/render/clip_view.h"

namespace {

using namespace kinema;

const std::string source_dir = KINEMA_SOURCE_DIR;
const std::string shared_cmu = source_dir + "/../shared/mocap/cmu/";

struct Clip {
  Skeleton skeleton;
  Motion motion;
};

// Loaded once per clip; nullptr when the files are absent.
const Clip* load(const std::string& asf, const std::string& amc) {
  static std::map<std::string, std::unique_ptr<Clip>> clips;
  auto& clip = clips[amc];
  if (!clip && std::filesystem::exists(amc)) {
    clip = std::make_unique<Clip>();
    clip->skeleton = read_asf(asf);
    clip->motion = read_amc(amc, clip->skeleton);
  }
  return clip.get();
}

const Clip* walk() { return load(shared_cmu + "07-walk.asf", shared_cmu + "07_05-walk.amc"); }
const Clip* sample() {
  return load(source_dir + "/data/sample.asf", source_dir + "/data/sample.amc");
}

render::Renderer& renderer() {
  static render::Renderer instance;
  return instance;
}

render::ClipOptions options(int width, int height) {
  render::ClipOptions o;
  o.width = width;
  o.height = height;
  return o;
}

void report(benchmark::State& state) {
  state.counters["frames/s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_RenderFrame(benchmark::State& state, const Clip* (*clip)(), int width, int height) {
  const Clip* c = clip();
  if (!c) return state.SkipWithError("../shared absent");
  const auto view = render::ClipView::analyse(c->skeleton, c->motion, options(width, height));
  render::render_frame(renderer(), view, 0);  // llvmpipe compiles shader variants on first use
  int frame = 0;
  for (auto _ : state) {
    Image image = render::render_frame(renderer(), view, frame);
    benchmark::DoNotOptimize(image.data.data());
    frame = (frame + 1) % view.frame_count();
  }
  report(state);
}

// What part of a frame costs what: everything, without the ground (grid and shadows),
// the ground without its shadows, without the figure, or nothing but the background.
enum class Parts { all, no_ground, no_shadow, no_figure, background };

void BM_Renderer(benchmark::State& state, const Clip* (*clip)(), int width, int height,
                 Parts parts = Parts::all) {
  const Clip* c = clip();
  if (!c) return state.SkipWithError("../shared absent");
  const auto view = render::ClipView::analyse(c->skeleton, c->motion, options(width, height));
  std::vector<render::Scene> scenes;
  for (int f = 0; f < view.frame_count(); ++f) {
    render::Scene scene = view.scene(f);
    if (parts == Parts::no_ground || parts == Parts::background) scene.ground.reset();
    if (parts == Parts::no_shadow) scene.ground->shadow_strength = 0;
    if (parts == Parts::no_figure || parts == Parts::background) scene.figures.clear();
    scenes.push_back(std::move(scene));
  }
  Pixels pixels;
  renderer().render(scenes[0], pixels);  // llvmpipe compiles shader variants on first use
  std::size_t frame = 0;
  for (auto _ : state) {
    renderer().render(scenes[frame], pixels);
    benchmark::DoNotOptimize(pixels.rgba.data());
    frame = (frame + 1) % scenes.size();
  }
  report(state);
}

#define KINEMA_RENDER_BENCH(function, clip, w, h)           \
  BENCHMARK_CAPTURE(function, clip##_##w##x##h, clip, w, h) \
      ->Unit(benchmark::kMillisecond)                       \
      ->UseRealTime()                                       \
      ->MeasureProcessCPUTime()

KINEMA_RENDER_BENCH(BM_RenderFrame, walk, 640, 480);
KINEMA_RENDER_BENCH(BM_RenderFrame, walk, 1280, 720);
KINEMA_RENDER_BENCH(BM_RenderFrame, sample, 640, 480);
KINEMA_RENDER_BENCH(BM_RenderFrame, sample, 1280, 720);
KINEMA_RENDER_BENCH(BM_Renderer, walk, 640, 480);
KINEMA_RENDER_BENCH(BM_Renderer, walk, 1280, 720);
#define KINEMA_RENDER_PARTS_BENCH(parts)                                             \
  BENCHMARK_CAPTURE(BM_Renderer, walk_640x480_##parts, walk, 640, 480, Parts::parts) \
      ->Unit(benchmark::kMillisecond)                                                \
      ->UseRealTime()                                                                \
      ->MeasureProcessCPUTime()
KINEMA_RENDER_PARTS_BENCH(no_ground);
KINEMA_RENDER_PARTS_BENCH(no_shadow);
KINEMA_RENDER_PARTS_BENCH(no_figure);
KINEMA_RENDER_PARTS_BENCH(background);

}  // namespace

BENCHMARK_MAIN();
