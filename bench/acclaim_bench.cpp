// Reader, forward-kinematics and warp-sampling throughput on a CMU clip (when ../shared is
// there), against issue 7's targets: AMC parsing at least 100 MB/s, forward kinematics at
// least 20 million bone transforms a second on one core.
//
//   build/bench/kinema_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <filesystem>

#include "kinema/base/file.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/mocap/kinematics.h"
#include "kinema/mocap/timewarp.h"

namespace {

const std::string source_dir = KINEMA_SOURCE_DIR;
const std::string walk_asf = source_dir + "/../shared/mocap/cmu/07-walk.asf";
const std::string walk_amc = source_dir + "/../shared/mocap/cmu/07_05-walk.amc";

bool have_walk() { return std::filesystem::exists(walk_amc); }

void BM_ParseAmcWalk(benchmark::State& state) {
  if (!have_walk()) return state.SkipWithError("../shared absent");
  const kinema::Skeleton skeleton = kinema::read_asf(walk_asf);
  const std::string text = kinema::read_file(walk_amc);
  const auto lines = std::count(text.begin(), text.end(), '\n');
  for (auto _ : state) benchmark::DoNotOptimize(kinema::parse_amc(text, walk_amc, skeleton));
  state.counters["lines/s"] =
      benchmark::Counter(double(lines) * state.iterations(), benchmark::Counter::kIsRate);
  state.SetBytesProcessed(std::int64_t(text.size()) * state.iterations());
}
BENCHMARK(BM_ParseAmcWalk)->Unit(benchmark::kMillisecond);

void BM_ParseAsfWalk(benchmark::State& state) {
  if (!have_walk()) return state.SkipWithError("../shared absent");
  const std::string text = kinema::read_file(walk_asf);
  for (auto _ : state) benchmark::DoNotOptimize(kinema::parse_asf(text, walk_asf));
}
BENCHMARK(BM_ParseAsfWalk)->Unit(benchmark::kMicrosecond);

// Frame by frame into one Pose, as the renderer samples a motion: forward kinematics
// alone, its output kept from frame to frame.
void BM_ForwardKinematicsWalk(benchmark::State& state) {
  if (!have_walk()) return state.SkipWithError("../shared absent");
  const kinema::Skeleton skeleton = kinema::read_asf(walk_asf);
  const kinema::Motion motion = kinema::read_amc(walk_amc, skeleton);
  kinema::Pose pose;
  for (auto _ : state) {
    for (int f = 0; f < motion.frame_count(); ++f) {
      kinema::forward_kinematics(skeleton, motion.frame(f), pose);
      benchmark::DoNotOptimize(pose.tip.data());
    }
    benchmark::ClobberMemory();
  }
  const double bones = double(motion.frame_count()) * double(skeleton.bones.size());
  state.counters["bone transforms/s"] =
      benchmark::Counter(bones * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ForwardKinematicsWalk)->Unit(benchmark::kMillisecond);

// The whole clip at once into fresh Poses (what ClipView does once per clip): the same
// forward kinematics plus allocating and first touching 3.7 KB a frame.
void BM_ForwardKinematicsWalkAllFrames(benchmark::State& state) {
  if (!have_walk()) return state.SkipWithError("../shared absent");
  const kinema::Skeleton skeleton = kinema::read_asf(walk_asf);
  const kinema::Motion motion = kinema::read_amc(walk_amc, skeleton);
  for (auto _ : state) benchmark::DoNotOptimize(kinema::forward_kinematics(skeleton, motion));
  state.counters["frames/s"] = benchmark::Counter(double(motion.frame_count()) * state.iterations(),
                                                  benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ForwardKinematicsWalkAllFrames)->Unit(benchmark::kMillisecond);

// Warp sampling: the walk slowed to 0.7x, every output frame slerped between two of the
// clip's (the sampler made once, as warp_motion and the renderer's sampling do).
void BM_WarpSampleWalk(benchmark::State& state) {
  if (!have_walk()) return state.SkipWithError("../shared absent");
  const kinema::Skeleton skeleton = kinema::read_asf(walk_asf);
  const kinema::Motion motion = kinema::read_amc(walk_amc, skeleton);
  const kinema::WarpCurve curve = kinema::speed_warp(motion, 0.7);
  const kinema::MotionSampler sampler(skeleton);
  std::vector<double> frame(std::size_t(motion.channel_count)), previous(frame.size());
  for (auto _ : state) {
    for (int f = 0; f < curve.new_frame_count(); ++f) {
      sampler.sample(motion, curve.old_frame_at(f),
                     f > 0 ? std::span<const double>(previous) : std::span<const double>(), frame);
      std::swap(frame, previous);
    }
    benchmark::DoNotOptimize(previous.data());
  }
  state.counters["frames/s"] = benchmark::Counter(
      double(curve.new_frame_count()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WarpSampleWalk)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
