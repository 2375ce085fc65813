// Smoothing the floor and the camera path (src/render/smoothing.h): the same results as
// the per-tap formulas it replaced, bounded cost at any frame rate, an exact sliding minimum.
#include "smoothing.h"  // src/render

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "support/test_support.h"

namespace kinema::render {
namespace {

// The formulas as they were before smoothing.h: exp() per tap, the window either cut and
// renormalised (the floor) or reaching past the ends into the mirrored path (the camera).
std::vector<double> cut_reference(const std::vector<double>& values, double sigma) {
  sigma = std::max(sigma, 1.0);
  const int n = int(values.size()), reach = int(std::ceil(3.0 * sigma));
  std::vector<double> out(values.size());
  for (int i = 0; i < n; ++i) {
    double sum = 0.0, weight = 0.0;
    for (int j = std::max(0, i - reach); j <= std::min(n - 1, i + reach); ++j) {
      const double w = std::exp(-0.5 * (j - i) * (j - i) / (sigma * sigma));
      sum += w * values[std::size_t(j)];
      weight += w;
    }
    out[std::size_t(i)] = sum / weight;
  }
  return out;
}

std::vector<Eigen::Vector3d> mirror_reference(const std::vector<Eigen::Vector3d>& root,
                                              double sigma) {
  sigma = std::max(1.0, sigma);
  const int n = int(root.size()), reach = int(std::ceil(3.0 * sigma));
  std::vector<Eigen::Vector3d> smooth(root.size());
  const auto at = [&](int g) -> Eigen::Vector3d {
    if (n == 1) return root[0];
    if (g < 0) return 2.0 * root[0] - root[std::size_t(std::min(-g, n - 1))];
    if (g >= n)
      return 2.0 * root[std::size_t(n - 1)] - root[std::size_t(std::max(2 * (n - 1) - g, 0))];
    return root[std::size_t(g)];
  };
  for (int f = 0; f < n; ++f) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double weight = 0.0;
    for (int g = f - reach; g <= f + reach; ++g) {
      const double w = std::exp(-0.5 * (g - f) * (g - f) / (sigma * sigma));
      sum += w * at(g);
      weight += w;
    }
    smooth[std::size_t(f)] = sum / weight;
  }
  return smooth;
}

// A walk-like track: a trend, a sway, noise.
std::vector<double> track(int n, double period, unsigned seed, double noise_sd = 0.1) {
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, noise_sd);
  std::vector<double> values(std::size_t(n), 0.0);
  for (int i = 0; i < n; ++i)
    values[std::size_t(i)] = 0.01 * i + std::sin(i / period) + noise(random);
  return values;
}

std::vector<Eigen::Vector3d> path(int n, double period) {
  const std::vector<double> x = track(n, period, 1), z = track(n, 1.7 * period, 2);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) points.emplace_back(x[std::size_t(i)], 0.0, 3.0 * z[std::size_t(i)]);
  return points;
}

TEST(GaussianSmooth, BitForBitTheFormulasItReplaced) {
  // Up to max_exact_sigma_frames the golden images depend on every bit.
  for (int n : {1, 2, 7, 400}) {
    for (double sigma : {0.3, 1.0, 2.5, 30.0, 60.0, 256.0}) {
      const std::vector<double> v = track(n, 20.0, 3);
      EXPECT_EQ(gaussian_smooth(std::span<const double>(v), sigma, SmoothEnds::renormalise),
                cut_reference(v, sigma))
          << n << " frames, sigma " << sigma;
      const std::vector<Eigen::Vector3d> p = path(n, 20.0);
      EXPECT_EQ(gaussian_smooth(std::span<const Eigen::Vector3d>(p), sigma, SmoothEnds::mirror),
                mirror_reference(p, sigma))
          << n << " frames, sigma " << sigma;
    }
  }
}

TEST(GaussianSmooth, EndsAsAsked) {
  // A steady line: mirrored ends keep it exactly; cut ends pull the ends inwards.
  std::vector<double> line;
  for (int i = 0; i < 100; ++i) line.push_back(2.0 * i);
  const auto mirrored = gaussian_smooth(std::span<const double>(line), 10.0, SmoothEnds::mirror);
  const auto cut = gaussian_smooth(std::span<const double>(line), 10.0, SmoothEnds::renormalise);
  EXPECT_NEAR(mirrored.front(), 0.0, 1e-9);
  EXPECT_NEAR(mirrored.back(), 198.0, 1e-9);
  EXPECT_GT(cut.front(), 10.0);
  EXPECT_LT(cut.back(), 188.0);
  EXPECT_NEAR(cut[50], 100.0, 1e-9);  // in the middle the window is whole
}

TEST(GaussianSmooth, WideWindowsOnACoarseGridStayClose) {
  // σ = 1000 frames is smoothed on blocks of 4; against the direct sum. No noise: the
  // mirrored ends pass the end point's own noise through (2·x(n-1) - x(k)), which the
  // blocks, mirrored through the last block's mean, average away.
  const int n = 15000;
  const double sigma = 1000.0;
  for (SmoothEnds ends : {SmoothEnds::renormalise, SmoothEnds::mirror}) {
    const std::vector<double> v = track(n, 1500.0, 4, 0.0);
    const std::vector<double> coarse = gaussian_smooth(std::span<const double>(v), sigma, ends);
    const std::vector<double> exact =
        detail::smooth_directly(std::span<const double>(v), sigma, ends);
    double worst = 0.0;
    int where = 0;
    for (int i = 0; i < n; ++i) {
      const double error = std::abs(coarse[std::size_t(i)] - exact[std::size_t(i)]);
      if (error > worst) worst = error, where = i;
    }
    std::printf("sigma %g on blocks: off by at most %.2g (frame %d)\n", sigma, worst, where);
    // The track spans 300 units and sways by ±1: off by under 1% of the sway.
    EXPECT_LT(worst, 0.01) << (ends == SmoothEnds::mirror ? "mirror" : "renormalise");
  }
}

TEST(GaussianSmooth, CostDoesNotGrowWithSigma) {
  // A million frames at σ of a million (render --fps 1e6 of a long clip): before, some
  // 6·10^12 taps; now about as many as at σ = 256.
  const std::vector<Eigen::Vector3d> p = path(1000000, 5000.0);
  const auto start = std::chrono::steady_clock::now();
  const auto smooth = gaussian_smooth(std::span<const Eigen::Vector3d>(p), 1e6, SmoothEnds::mirror);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(smooth.size(), p.size());
  EXPECT_LT(seconds, 2.0 * test::time_limit_scale);
  for (const auto& q : smooth) ASSERT_TRUE(q.allFinite());
}

TEST(SlidingMinimum, ExactlyTheWindowsMinimum) {
  std::mt19937 random(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int n : {0, 1, 2, 13, 500}) {
    std::vector<double> v(static_cast<std::size_t>(n));
    for (double& x : v) x = uniform(random);
    if (n > 5) v[3] = v[4] = v[5];  // ties
    for (int reach : {0, 1, 3, 40, n, 10 * n + 1}) {
      const std::vector<double> fast = sliding_minimum(v, reach);
      for (int f = 0; f < n; ++f) {
        double least = 1e300;
        for (int g = std::max(0, f - reach); g <= std::min(n - 1, f + reach); ++g)
          least = std::min(least, v[std::size_t(g)]);
        ASSERT_EQ(fast[std::size_t(f)], least) << n << " values, reach " << reach << ", at " << f;
      }
    }
  }
}

}  // namespace
}  // namespace kinema::render
