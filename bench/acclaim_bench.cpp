// Reader and forward-kinematics throughput on the sample and (when present) a CMU clip.
//
//   build/bench/kinema_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <filesystem>

#include "kinema/acclaim.h"
#include "kinema/file.h"
#include "kinema/kinematics.h"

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
}
BENCHMARK(BM_ParseAmcWalk)->Unit(benchmark::kMillisecond);

void BM_ParseAsfWalk(benchmark::State& state) {
  if (!have_walk()) return state.SkipWithError("../shared absent");
  const std::string text = kinema::read_file(walk_asf);
  for (auto _ : state) benchmark::DoNotOptimize(kinema::parse_asf(text, walk_asf));
}
BENCHMARK(BM_ParseAsfWalk)->Unit(benchmark::kMicrosecond);

void BM_ForwardKinematicsWalk(benchmark::State& state) {
  if (!have_walk()) return state.SkipWithError("../shared absent");
  const kinema::Skeleton skeleton = kinema::read_asf(walk_asf);
  const kinema::Motion motion = kinema::read_amc(walk_amc, skeleton);
  for (auto _ : state) benchmark::DoNotOptimize(kinema::forward_kinematics(skeleton, motion));
  state.counters["frames/s"] = benchmark::Counter(double(motion.frame_count()) * state.iterations(),
                                                  benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ForwardKinematicsWalk)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
