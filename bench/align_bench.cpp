// kinema align on long motions, against issue 26's target: two 10,000-frame motions with a
// band of a tenth in under 1 s on one core and under 100 MB; the DTW alone at three
// lengths, to show its cost grows with length times band (cells/s stays put).
//
//   taskset -c 1 build/bench/kinema_align_bench --benchmark_repetitions=3
//   /usr/bin/time -f %M build/bench/kinema_align_bench --benchmark_filter=BM_AlignClips
#include <benchmark/benchmark.h>

#include <cmath>

#include "kinema/align/align.h"
#include "kinema/mocap/io/read_clip.h"

namespace {

const std::string source_dir = KINEMA_SOURCE_DIR;

// The sample walk played over and over to `frames` frames (it starts again at each join:
// the DTW's work does not depend on what the frames hold).
kinema::Clip long_walk(int frames) {
  kinema::Clip clip =
      kinema::read_clip(source_dir + "/data/sample.asf", source_dir + "/data/sample.amc");
  const std::vector<double> one = clip.motion.channels;
  const std::size_t frame = std::size_t(clip.motion.channel_count);
  clip.motion.channels.clear();
  while (clip.motion.channels.size() < std::size_t(frames) * frame)
    clip.motion.channels.insert(clip.motion.channels.end(), one.begin(), one.end());
  clip.motion.channels.resize(std::size_t(frames) * frame);
  return clip;
}

// The same retimed by a slow swing of speed (0.7x to 1.4x), as long again.
kinema::Clip swung(const kinema::Clip& clip) {
  std::vector<kinema::WarpKnot> knots{{0, 0, false}};
  const double last = clip.motion.frame_count() - 1;
  for (int u = 0; knots.back().old_frame < last; ++u) {
    const double speed = std::exp2(0.5 * std::sin(2 * 3.14159265 * u / 2000.0));
    knots.push_back({u + 1.0, std::min(knots.back().old_frame + speed, last), false});
  }
  kinema::Clip out = clip;
  out.motion =
      kinema::warp_motion(clip.skeleton, clip.motion,
                          kinema::WarpCurve(std::move(knots), clip.motion.frames_per_second));
  return out;
}

void BM_AlignClips(benchmark::State& state) {
  const kinema::Clip a = long_walk(int(state.range(0)));
  const kinema::Clip b = swung(a);
  for (auto _ : state) benchmark::DoNotOptimize(kinema::align_clips(a, b, {}));
  state.counters["frames"] = double(a.motion.frame_count());
  state.counters["motion frames"] = double(b.motion.frame_count());
}
BENCHMARK(BM_AlignClips)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_BandedDtw(benchmark::State& state) {
  const kinema::Clip a = long_walk(int(state.range(0)));
  const kinema::Clip b = swung(a);
  const std::vector<int> joints = kinema::select_joints(a.skeleton, {});
  const kinema::FrameFeatures fa = kinema::motion_features(a.skeleton, a.motion, joints, 0);
  const kinema::FrameFeatures fb = kinema::motion_features(b.skeleton, b.motion, joints, 0);
  const int width = int(0.1 * std::max(fa.frames, fb.frames));
  const kinema::DtwBand band = kinema::sakoe_chiba_band(fa.frames, fb.frames, width,
                                                        double(fb.frames - 1) / (fa.frames - 1));
  for (auto _ : state) benchmark::DoNotOptimize(kinema::banded_dtw(fa, fb, band, false));
  state.counters["cells/s"] = benchmark::Counter(double(band.cells()) * double(state.iterations()),
                                                 benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BandedDtw)->Arg(2500)->Arg(5000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
