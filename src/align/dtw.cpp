#include "kinema/align/dtw.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace kinema {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

// The step that reached a cell, traced back from the end.
enum Step : std::uint8_t { diagonal = 0, from_above = 1, from_left = 2 };

// One row of accumulated costs over the band's columns lo..hi.
struct CostRow {
  int lo = 0, hi = -1;
  std::vector<double> cost;
  double at(int j) const { return j >= lo && j <= hi ? cost[std::size_t(j - lo)] : infinity; }
};

}  // namespace

double frame_distance(std::span<const float> a, std::span<const float> b) {
  const Eigen::Map<const Eigen::VectorXf> va(a.data(), Eigen::Index(a.size()));
  const Eigen::Map<const Eigen::VectorXf> vb(b.data(), Eigen::Index(b.size()));
  return double((va - vb).squaredNorm());
}

long long DtwBand::cells() const {
  long long count = 0;
  for (int i = 0; i < rows(); ++i)
    count += std::max(0, hi[std::size_t(i)] - lo[std::size_t(i)] + 1);
  return count;
}

DtwBand sakoe_chiba_band(int rows, int cols, int half_width, double slope) {
  DtwBand band;
  band.lo.resize(std::size_t(std::max(rows, 0)));
  band.hi.resize(band.lo.size());
  for (int i = 0; i < rows; ++i) {
    const double centre = i * slope;
    band.lo[std::size_t(i)] = std::max(0, int(std::ceil(centre - half_width - 1e-9)));
    band.hi[std::size_t(i)] = std::min(cols - 1, int(std::floor(centre + half_width + 1e-9)));
  }
  return band;
}

namespace {

// Where each row's steps start in one array of the band's cells; the last is their count.
std::vector<long long> row_starts(const DtwBand& band) {
  const int rows = band.rows();
  std::vector<long long> row_start(std::size_t(rows) + 1, 0);
  for (int i = 0; i < rows; ++i)
    row_start[std::size_t(i) + 1] =
        row_start[std::size_t(i)] +
        std::max(0, band.hi[std::size_t(i)] - band.lo[std::size_t(i)] + 1);
  return row_start;
}

// Row i's accumulated costs into `current` (its band already set), from `previous`, and the
// step that reached each cell into `row_steps`.
void fill_row(int i, const std::span<const float> a, const FrameFeatures& motion,
              const CostRow& previous, CostRow& current, std::uint8_t* row_steps) {
  current.cost.assign(std::size_t(std::max(0, current.hi - current.lo + 1)), infinity);
  for (int j = current.lo; j <= current.hi; ++j) {
    double before = 0.0;
    Step step = diagonal;
    if (i > 0 || j > 0) {
      const double d = previous.at(j - 1), up = previous.at(j), left = current.at(j - 1);
      before = d;
      if (up < before) before = up, step = from_above;
      if (left < before) before = left, step = from_left;
    }
    row_steps[j - current.lo] = step;
    if (before == infinity) continue;
    current.cost[std::size_t(j - current.lo)] = before + frame_distance(a, motion.frame(j));
  }
}

// The path from (0, 0) to (`row`, `col`), followed back through the steps.
std::vector<std::array<int, 2>> trace_back(const std::vector<std::uint8_t>& steps,
                                           const std::vector<long long>& row_start,
                                           const DtwBand& band, int row, int col) {
  std::vector<std::array<int, 2>> cells;
  int i = row, j = col;
  while (true) {
    cells.push_back({i, j});
    if (i == 0 && j == 0) break;
    const Step step =
        Step(steps[std::size_t(row_start[std::size_t(i)] + (j - band.lo[std::size_t(i)]))]);
    if (step != from_left) --i;
    if (step != from_above) --j;
  }
  std::reverse(cells.begin(), cells.end());
  return cells;
}

}  // namespace

DtwPath banded_dtw(const FrameFeatures& reference, const FrameFeatures& motion, const DtwBand& band,
                   bool open_end) {
  if (reference.size != motion.size || band.rows() != reference.frames)
    throw std::invalid_argument("banded_dtw: features of " + std::to_string(reference.size) +
                                " and " + std::to_string(motion.size) + " values, a band of " +
                                std::to_string(band.rows()) + " rows for " +
                                std::to_string(reference.frames));
  DtwPath result;
  const int rows = reference.frames, cols = motion.frames;
  if (rows == 0 || cols == 0 || band.lo[0] != 0) return result;
  const std::vector<long long> row_start = row_starts(band);
  std::vector<std::uint8_t> steps(std::size_t(row_start.back()));

  CostRow previous, current;
  int best_row = -1;
  double best_per_step = infinity, best_cost = infinity;
  for (int i = 0; i < rows; ++i) {
    current.lo = band.lo[std::size_t(i)];
    current.hi = band.hi[std::size_t(i)];
    fill_row(i, reference.frame(i), motion, previous, current,
             steps.data() + row_start[std::size_t(i)]);
    if (open_end && current.hi == cols - 1) {
      const double cost = current.at(cols - 1);
      if (cost / (i + cols) < best_per_step)
        best_per_step = cost / (i + cols), best_row = i, best_cost = cost;
    }
    std::swap(previous, current);
  }
  if (!open_end && previous.hi == cols - 1 && previous.at(cols - 1) < infinity)
    best_row = rows - 1, best_cost = previous.at(cols - 1);
  if (best_row < 0 || best_cost == infinity) return result;

  result.reached = true;
  result.cost = best_cost;
  result.cells = trace_back(steps, row_start, band, best_row, cols - 1);
  return result;
}

// ---------------------------------------------------------------------------------------------
// The curve

MonotoneCubic::MonotoneCubic(std::vector<double> x, std::vector<double> y, double max_slope)
    : x_(std::move(x)), y_(std::move(y)), tangent_(x_.size(), 0.0) {
  const std::size_t n = x_.size();
  if (n < 2) return;
  std::vector<double> secant(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) secant[k] = (y_[k + 1] - y_[k]) / (x_[k + 1] - x_[k]);
  tangent_[0] = secant[0];
  tangent_[n - 1] = secant[n - 2];
  for (std::size_t k = 1; k + 1 < n; ++k)
    tangent_[k] = secant[k - 1] * secant[k] > 0 ? (secant[k - 1] + secant[k]) / 2 : 0.0;
  // Fritsch and Carlson (1980): tangents within a circle of radius 3 of the secant keep
  // each piece monotone.
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (secant[k] == 0.0) {
      tangent_[k] = tangent_[k + 1] = 0.0;
      continue;
    }
    const double a = tangent_[k] / secant[k], b = tangent_[k + 1] / secant[k];
    const double r = a * a + b * b;
    if (r > 9.0) {
      const double t = 3.0 / std::sqrt(r);
      tangent_[k] = t * a * secant[k];
      tangent_[k + 1] = t * b * secant[k];
    }
  }
  for (double& t : tangent_) t = std::min(t, max_slope);
}

double MonotoneCubic::operator()(double x) const {
  if (x_.size() < 2) return y_.empty() ? 0.0 : y_[0];
  if (x <= x_.front()) return y_.front();
  if (x >= x_.back()) return y_.back();
  const std::size_t k = std::size_t(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin()) - 1;
  const double h = x_[k + 1] - x_[k], t = (x - x_[k]) / h;
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * y_[k] + (t3 - 2 * t2 + t) * h * tangent_[k] +
         (-2 * t3 + 3 * t2) * y_[k + 1] + (t3 - t2) * h * tangent_[k + 1];
}

namespace {

// Each row's mean column: the staircase read as one value a row.
std::vector<double> row_means(std::span<const std::array<int, 2>> path) {
  const int rows = path.back()[0] + 1;
  std::vector<double> sum(std::size_t(rows), 0.0), count(std::size_t(rows), 0.0);
  for (const auto& [i, j] : path) sum[std::size_t(i)] += j, count[std::size_t(i)] += 1;
  for (std::size_t i = 0; i < sum.size(); ++i) sum[i] /= count[i];
  return sum;
}

// The weighted least-squares parabola through (i, y[i]) for |i - x| <= radius (triangular
// weights), read at x. A parabola, not a line: a line's value is biased by the curve's
// bend (by y''·radius²/12), which at a 2x speed swing is most of a frame.
double local_fit(const std::vector<double>& y, double x, double radius) {
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d right = Eigen::Vector3d::Zero();
  const int lo = std::max(0, int(std::ceil(x - radius)));
  const int hi = std::min(int(y.size()) - 1, int(std::floor(x + radius)));
  for (int i = lo; i <= hi; ++i) {
    const double dx = (i - x) / (radius + 1.0), w = 1.0 - std::abs(dx);
    const Eigen::Vector3d basis(1.0, dx, dx * dx);
    normal += w * basis * basis.transpose();
    right += w * y[std::size_t(i)] * basis;
  }
  // Too few points for a parabola (a short path): their weighted mean.
  if (hi - lo < 3 || std::abs(normal.determinant()) < 1e-12) return right[0] / normal(0, 0);
  return normal.ldlt().solve(right)[0];
}

// Knot values whose slopes lie in [lo, hi]: clamped forwards from the first, and with a
// fixed end also backwards from the last, so that both ends stay where the path is.
void limit_slopes(const std::vector<double>& x, std::vector<double>& y, double lo, double hi,
                  bool end_fixed) {
  const double last = y.back();
  for (std::size_t k = 1; k < y.size(); ++k) {
    const double h = x[k] - x[k - 1];
    y[k] = std::clamp(y[k], y[k - 1] + lo * h, y[k - 1] + hi * h);
  }
  if (!end_fixed) return;
  y.back() = last;
  for (std::size_t k = y.size() - 1; k-- > 0;) {
    const double h = x[k + 1] - x[k];
    y[k] = std::clamp(y[k], y[k + 1] - hi * h, y[k + 1] - lo * h);
  }
  y.front() = 0.0;
}

}  // namespace

std::vector<double> fit_warp_curve(std::span<const std::array<int, 2>> path, const CurveFit& fit) {
  if (path.empty()) return {};
  const std::vector<double> means = row_means(path);
  const int rows = int(means.size());
  if (rows == 1) return {0.0};
  const int spacing = std::max(1, fit.knot_spacing);
  std::vector<double> x, y;
  for (int k = 0; k < rows - 1; k += spacing) x.push_back(k);
  // The last knot at the last row; one too close to the one before it is moved there.
  if (rows - 1 - x.back() < spacing / 2.0 && x.size() > 1) x.pop_back();
  x.push_back(rows - 1);
  for (double at : x) y.push_back(local_fit(means, at, spacing));
  y.front() = 0.0;
  if (fit.end_fixed) y.back() = path.back()[1];
  const double max_speed = std::max(1.0, fit.max_speed);
  limit_slopes(x, y, 1.0 / max_speed, max_speed, fit.end_fixed);
  const MonotoneCubic curve(x, y, max_speed);
  std::vector<double> values(static_cast<std::size_t>(rows));
  std::vector<double> rows_x(values.size());
  for (int i = 0; i < rows; ++i) values[std::size_t(i)] = curve(i), rows_x[std::size_t(i)] = i;
  // The cubic's slope may pass a knot's between knots: the limits hold frame by frame.
  limit_slopes(rows_x, values, 1.0 / max_speed, max_speed, fit.end_fixed);
  return values;
}

}  // namespace kinema
