// Centred Gaussian smoothing of a per-frame track (the floor's height, the camera's path)
// and the sliding minimum under the floor: both O(frames) whatever the frame rate.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <deque>
#include <span>
#include <type_traits>
#include <vector>

namespace kinema::render {

// What the window sees past the first and last frames.
enum class SmoothEnds {
  // Nothing: the window is cut at the ends and its weights renormalised. A track that
  // only wanders (the floor's height) stays level at its ends.
  renormalise,
  // The track mirrored through its end points (x(-k) = 2·x(0) - x(k)): a track moving
  // steadily (a runner's path) stays on its line at the ends instead of trailing behind.
  mirror,
};

// Above this σ (in frames) the track is smoothed on a coarser grid, so that the window,
// and the cost per frame, stay bounded (`render --fps 1e6`). At 120 frames/s, σ of half a
// second is 60 frames: every clip at a usual rate is smoothed exactly, frame by frame.
constexpr double max_exact_sigma_frames = 256.0;

namespace detail {

template <class T>
T zero() {
  if constexpr (std::is_arithmetic_v<T>) {
    return T(0);
  } else {
    return T::Zero();
  }
}

// The direct sum, σ ≥ 1 frames. The weights are worked out once; the sums run over the
// window in the same order as they always have, so results do not change by a bit.
template <class T>
std::vector<T> smooth_directly(std::span<const T> values, double sigma, SmoothEnds ends) {
  const int n = int(values.size()), reach = int(std::ceil(3.0 * sigma));
  std::vector<double> kernel(std::size_t(reach) + 1);
  for (int k = 0; k <= reach; ++k)
    kernel[std::size_t(k)] = std::exp(-0.5 * k * k / (sigma * sigma));
  const auto at = [&](int g) -> T {
    if (n == 1) return values[0];
    if (g < 0) return 2.0 * values[0] - values[std::size_t(std::min(-g, n - 1))];
    if (g >= n)
      return 2.0 * values[std::size_t(n - 1)] - values[std::size_t(std::max(2 * (n - 1) - g, 0))];
    return values[std::size_t(g)];
  };
  std::vector<T> out(values.size());
  for (int i = 0; i < n; ++i) {
    const bool cut = ends == SmoothEnds::renormalise;
    const int first = cut ? std::max(0, i - reach) : i - reach;
    const int last = cut ? std::min(n - 1, i + reach) : i + reach;
    T sum = zero<T>();
    double weight = 0.0;
    for (int g = first; g <= last; ++g) {
      const double w = kernel[std::size_t(std::abs(g - i))];
      sum += w * at(g);
      weight += w;
    }
    out[std::size_t(i)] = sum / weight;
  }
  return out;
}

}  // namespace detail

// A centred Gaussian moving average of `values` with standard deviation `sigma_frames`
// (at least 1). Above max_exact_sigma_frames, blocks of s frames are averaged, smoothed
// with σ/s (≤ max_exact_sigma_frames) and interpolated back linearly between the blocks'
// centres: a track smoothed that widely is nearly straight over a block, and the cost per
// frame stays bounded.
template <class T>
std::vector<T> gaussian_smooth(std::span<const T> values, double sigma_frames, SmoothEnds ends) {
  const double sigma = std::max(sigma_frames, 1.0);
  if (values.empty()) return {};
  if (sigma <= max_exact_sigma_frames) return detail::smooth_directly(values, sigma, ends);

  const std::size_t n = values.size();
  const std::size_t s = std::size_t(std::ceil(sigma / max_exact_sigma_frames));
  const std::size_t blocks = (n + s - 1) / s;
  std::vector<T> means(blocks);
  std::vector<double> centres(blocks);
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t first = b * s, last = std::min(n, first + s);
    T sum = detail::zero<T>();
    for (std::size_t i = first; i < last; ++i) sum += values[i];
    means[b] = sum / double(last - first);
    centres[b] = 0.5 * double(first + last - 1);
  }
  const std::vector<T> smooth =
      detail::smooth_directly(std::span<const T>(means), sigma / double(s), ends);
  // Linear between the two nearest centres, and on along the end segments for the half
  // block before the first centre and after the last, where the track keeps its slope.
  std::vector<T> out(n);
  std::size_t b = 0;  // the segment from centre b to centre b + 1
  for (std::size_t i = 0; i < n; ++i) {
    if (blocks == 1) {
      out[i] = smooth[0];
      continue;
    }
    while (b + 2 < blocks && centres[b + 1] <= double(i)) ++b;
    const double t = (double(i) - centres[b]) / (centres[b + 1] - centres[b]);
    out[i] = (1.0 - t) * smooth[b] + t * smooth[b + 1];
  }
  return out;
}

// The least of values[f - reach .. f + reach] (cut at the ends) for every f, in O(n): a
// queue of indices whose values increase, the front the window's minimum.
inline std::vector<double> sliding_minimum(std::span<const double> values, int reach) {
  const int n = int(values.size());
  reach = std::min(reach, n);  // a wider window is the whole track; and f + reach cannot overflow
  std::vector<double> out(values.size());
  std::deque<int> queue;
  int next = 0;  // the next index to enter the window
  for (int f = 0; f < n; ++f) {
    for (; next < n && next <= f + reach; ++next) {
      while (!queue.empty() && values[std::size_t(queue.back())] >= values[std::size_t(next)])
        queue.pop_back();
      queue.push_back(next);
    }
    while (queue.front() < f - reach) queue.pop_front();
    out[std::size_t(f)] = values[std::size_t(queue.front())];
  }
  return out;
}

}  // namespace kinema::render
