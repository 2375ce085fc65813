#include "kinema/oiio/compare.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <system_error>
#include <thread>

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/file_kind.h"

namespace kinema {
namespace fs = std::filesystem;
namespace {

std::string size_text(const OIIO::ImageSpec& spec) {
  return std::to_string(spec.width) + "x" + std::to_string(spec.height) + " with " +
         std::to_string(spec.nchannels) + (spec.nchannels == 1 ? " channel" : " channels");
}

// The bytes that the pairs in flight hold (DirectoryCompareOptions::max_memory_bytes),
// shared by the workers. Each pair takes its share once, all at once, and gives it back
// when it is done, so that no worker waits while holding memory.
class MemoryBudget {
 public:
  explicit MemoryBudget(std::uint64_t total)
      : total_(std::max<std::uint64_t>(total, 1)), free_(total_) {}
  // Waits until `bytes` are free (at most the whole budget: a larger pair runs alone).
  std::uint64_t take(std::uint64_t bytes) {
    bytes = std::min(bytes, total_);
    std::unique_lock lock(mutex_);
    freed_.wait(lock, [&] { return free_ >= bytes; });
    free_ -= bytes;
    return bytes;
  }
  void give_back(std::uint64_t bytes) {
    {
      std::lock_guard lock(mutex_);
      free_ += bytes;
    }
    freed_.notify_all();
  }

 private:
  const std::uint64_t total_;
  std::uint64_t free_;
  std::mutex mutex_;
  std::condition_variable freed_;
};

// One pair's share of the budget, given back when it goes.
class Reservation {
 public:
  explicit Reservation(MemoryBudget& budget) : budget_(budget) {}
  ~Reservation() {
    if (bytes_) budget_.give_back(bytes_);
  }
  Reservation(const Reservation&) = delete;
  Reservation& operator=(const Reservation&) = delete;
  void take(std::uint64_t bytes) { bytes_ = budget_.take(bytes); }  // once

 private:
  MemoryBudget& budget_;
  std::uint64_t bytes_ = 0;
};

// What a pair of images of these sizes holds while it is compared and reported: the
// decoded pixels, and for reports floats of both and two 8-bit RGB difference images
// (compare_report.cpp). `b` null: one image (identical bytes).
std::uint64_t pair_bytes(const OIIO::ImageSpec& a, const OIIO::ImageSpec* b, bool reports) {
  const std::uint64_t pixels = std::uint64_t(a.width) * std::uint64_t(a.height);
  std::uint64_t bytes = a.image_bytes() + (b ? b->image_bytes() : 0);
  if (reports) bytes += pixels * (4 * std::uint64_t(a.nchannels + (b ? b->nchannels : 0)) + 6);
  return bytes;
}

// A worker's pixel memory, reused from pair to pair while it is small (fresh memory costs
// page faults, png.h); the pixels of a large image are given back with its pair.
struct Storage {
  std::vector<std::uint8_t> expected, actual;
  void trim() {
    constexpr std::size_t kept_bytes = std::size_t(64) << 20;
    for (auto* v : {&expected, &actual})
      if (v->capacity() > kept_bytes) std::vector<std::uint8_t>().swap(*v);
  }
};

// Decides one pair present on both sides.
void compare_pair(const std::string& expected_path, const std::string& actual_path,
                  const CompareThresholds& thresholds, PairResult& pair,
                  std::optional<OIIO::ImageBuf>& expected, std::optional<OIIO::ImageBuf>& actual,
                  Storage& storage, Reservation& reservation, bool reports) {
  const std::string expected_bytes = read_file(expected_path);
  const std::string actual_bytes = read_file(actual_path);
  if (expected_bytes == actual_bytes) {
    // Passes without a comparison, but only as an image: the same bytes that do not
    // decode (a file blessed by mistake, an empty one) are a failure, not a pass.
    const ImageHeader header = read_image_header(actual_path, actual_bytes);
    reservation.take(pair_bytes(header.spec, nullptr, reports));
    actual = decode_image(actual_path, actual_bytes, header, &storage.actual);
    pair.identical_bytes = true;
    return;
  }
  const ImageHeader e = read_image_header(expected_path, expected_bytes);
  const ImageHeader a = read_image_header(actual_path, actual_bytes);
  // Before decoding: sizes that differ are that pair's failure, whatever the pixels.
  if (compared_channels(e.spec, a.spec) == 0) {
    pair.status = PairStatus::failed;
    pair.problem = "expected " + size_text(e.spec) + ", got " + size_text(a.spec);
    if (reports) reservation.take(pair_bytes(e.spec, &a.spec, false));  // reports decode them
    return;
  }
  reservation.take(pair_bytes(e.spec, &a.spec, reports));
  expected = decode_image(expected_path, expected_bytes, e, &storage.expected);
  actual = decode_image(actual_path, actual_bytes, a, &storage.actual);
  // One thread per comparison: the pool runs as many comparisons as there are cores.
  pair.comparison = compare_images(*expected, *actual, thresholds, pair.relative_path, 1);
  pair.compared = true;
  if (!pair.comparison.passed) pair.status = PairStatus::failed;
}

}  // namespace

bool is_image_path(std::string_view path) {
  switch (file_kind_for_path(path)) {
    case FileKind::png:
    case FileKind::jpeg:
    case FileKind::tiff:
    case FileKind::exr:
    case FileKind::hdr:
    case FileKind::bmp:
    case FileKind::tga:
    case FileKind::ppm:
      return true;
    default:
      return false;
  }
}

std::vector<std::string> list_images(const std::string& directory) {
  std::error_code error;
  if (!fs::is_directory(directory, error)) fail_at(directory, 0, "not a directory");
  std::vector<std::string> paths;
  fs::recursive_directory_iterator it(directory, error), end;
  if (error) fail_at(directory, 0, "cannot read directory: " + error.message());
  for (; it != end; it.increment(error)) {
    if (error) fail_at(directory, 0, "cannot read directory: " + error.message());
    const fs::path& path = it->path();
    if (path.filename().string().starts_with(".")) {
      if (it->is_directory(error)) it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file(error) || !is_image_path(path.string())) continue;
    paths.push_back(path.lexically_relative(directory).generic_string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

namespace {

// Every path of either side, in order: a pair for each, missing or added when one side
// lacks it, to be compared (passed, for now) when both hold it.
std::vector<PairResult> pair_paths(const std::string& expected_dir, const std::string& actual_dir) {
  std::map<std::string, int> sides;  // 1: expected, 2: actual, 3: both
  for (const std::string& path : list_images(expected_dir)) sides[path] |= 1;
  for (const std::string& path : list_images(actual_dir)) sides[path] |= 2;
  std::vector<PairResult> pairs;
  for (const auto& [path, side] : sides) {
    PairResult pair;
    pair.relative_path = path;
    if (side == 1) pair.status = PairStatus::missing;
    if (side == 2) pair.status = PairStatus::added;
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

// Compares the pairs on up to options.threads threads, each taking the next pair as it is
// done, within the memory budget.
void compare_pairs(const std::string& expected_dir, const std::string& actual_dir,
                   const DirectoryCompareOptions& options, std::vector<PairResult>& pairs) {
  std::atomic<std::size_t> next{0};
  MemoryBudget budget(options.max_memory_bytes);
  const auto work = [&] {
    Storage storage;
    for (std::size_t i = next++; i < pairs.size(); i = next++) {
      PairResult& pair = pairs[i];
      Reservation reservation(budget);  // given back after on_pair, with the images
      std::optional<OIIO::ImageBuf> expected, actual;
      const auto pair_started = std::chrono::steady_clock::now();
      if (pair.status == PairStatus::passed) {
        const std::string expected_path = (fs::path(expected_dir) / pair.relative_path).string();
        const std::string actual_path = (fs::path(actual_dir) / pair.relative_path).string();
        // Whatever goes wrong with one pair is that pair's failure; the others go on.
        try {
          compare_pair(expected_path, actual_path, options.thresholds, pair, expected, actual,
                       storage, reservation, bool(options.on_pair));
        } catch (const std::exception& e) {
          pair.status = PairStatus::failed;
          pair.problem = e.what();
        }
      }
      pair.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - pair_started).count();
      if (options.on_pair) {
        options.on_pair(i, pair, expected ? &*expected : nullptr, actual ? &*actual : nullptr);
      }
      expected.reset();
      actual.reset();
      storage.trim();
    }
  };
  const int threads = int(std::clamp<std::size_t>(std::size_t(std::max(options.threads, 1)), 1,
                                                  std::max<std::size_t>(pairs.size(), 1)));
  std::vector<std::jthread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(work);
  work();
}  // the workers joined here

void count_outcomes(DirectoryComparison& result) {
  for (const PairResult& pair : result.pairs) {
    switch (pair.status) {
      case PairStatus::passed:
        ++result.passed;
        if (pair.compared && pair.comparison.warned) ++result.warned;
        break;
      case PairStatus::failed:
        ++result.failed;
        break;
      case PairStatus::missing:
        ++result.missing;
        break;
      case PairStatus::added:
        ++result.added;
        break;
    }
  }
}

}  // namespace

DirectoryComparison compare_directories(const std::string& expected_dir,
                                        const std::string& actual_dir,
                                        const DirectoryCompareOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  DirectoryComparison result;
  result.expected_dir = expected_dir;
  result.actual_dir = actual_dir;
  result.thresholds = options.thresholds;
  result.pairs = pair_paths(expected_dir, actual_dir);
  compare_pairs(expected_dir, actual_dir, options, result.pairs);
  count_outcomes(result);
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

std::string format_pair(const PairResult& pair, const CompareThresholds& thresholds) {
  static const char* channel_names[] = {"R", "G", "B", "A"};
  switch (pair.status) {
    case PairStatus::missing:
      return "MISSING " + pair.relative_path;
    case PairStatus::added:
      return "NEW " + pair.relative_path;
    default:
      break;
  }
  const char* verdict = pair.status == PairStatus::failed ? "FAIL"
                        : pair.comparison.warned          ? "WARN"
                                                          : "PASS";
  std::string line = std::string(verdict) + " " + pair.relative_path;
  if (!pair.problem.empty()) return line + ": " + pair.problem;
  if (pair.identical_bytes) return line + ": identical files";
  const CompareResult& r = pair.comparison;
  const bool warning = pair.status != PairStatus::failed && r.warned;
  char figures[256];
  std::snprintf(figures, sizeof figures,
                ": %lld pixels (%.3g%%) over %g, max error %.6g at (%d, %d, %s), RMS %.6g, "
                "PSNR %.4g dB",
                warning ? r.pixels_over_warn : r.pixels_over,
                r.pixel_count ? 100.0 * double(warning ? r.pixels_over_warn : r.pixels_over) /
                                    double(r.pixel_count)
                              : 0.0,
                warning ? thresholds.warn : thresholds.fail, r.max_error, r.max_x, r.max_y,
                r.max_channel >= 0 && r.max_channel < 4 ? channel_names[r.max_channel] : "?",
                r.rms_error, r.peak_snr_db);
  return line + figures;
}

std::string format_summary(const DirectoryComparison& c) {
  return std::to_string(c.passed) + " passed, " + std::to_string(c.failed) + " failed, " +
         std::to_string(c.missing) + " missing, " + std::to_string(c.added) + " new";
}

}  // namespace kinema
