// Dynamic time warping over per-frame feature vectors, in a Sakoe–Chiba band, and the
// smooth monotone curve made of its path.
//
// The cost of a path is the sum of the squared Euclidean distances of the frame pairs it
// visits; D(i, j) = d(i, j) + min(D(i-1, j-1), D(i-1, j), D(i, j-1)), ties broken in that
// order (the diagonal first), so that two correct implementations agree cell for cell.
// Memory is linear in the band: two rows of costs, and one byte per band cell for the step
// that reached it, which the path is traced back through.
#pragma once

#include <array>
#include <span>
#include <vector>

namespace kinema {

// Frames × size features, row-major. float: half the memory and twice the vector width of
// double, and the distances they feed are sums of a few hundred terms.
struct FrameFeatures {
  int frames = 0;
  int size = 0;
  std::vector<float> values;

  std::span<const float> frame(int i) const {
    return {values.data() + std::size_t(i) * std::size_t(size), std::size_t(size)};
  }
};

// Squared Euclidean distance between two feature rows of one size.
double frame_distance(std::span<const float> a, std::span<const float> b);

// The band: for each reference row i, the motion columns lo[i]..hi[i] (empty when lo > hi).
// Both bounds never decrease from row to row.
struct DtwBand {
  std::vector<int> lo, hi;
  int rows() const { return int(lo.size()); }
  long long cells() const;
};

// Columns within `half_width` of the line from (0, 0) with `slope` columns per row.
// `slope` is (cols - 1) / (rows - 1) for two motions that start and end together, and 1
// for an open end at the same rate.
DtwBand sakoe_chiba_band(int rows, int cols, int half_width, double slope);

struct DtwPath {
  double cost = 0.0;                      // summed d(i, j) along the path
  std::vector<std::array<int, 2>> cells;  // (reference row, motion column), from (0, 0)
  bool reached = false;                   // false when the band does not join the corners
};

// The cheapest path from (0, 0) inside `band` to (rows - 1, cols - 1), or with `open_end`
// to the motion's last column at whichever reference row is cheapest per step
// (D(i, cols-1) / (i + cols)): the motion matches a beginning of the reference. The
// features must have one size; std::invalid_argument otherwise or for a band of other rows.
DtwPath banded_dtw(const FrameFeatures& reference, const FrameFeatures& motion, const DtwBand& band,
                   bool open_end);

// How a path becomes a curve (fit_warp_curve).
struct CurveFit {
  // Knots every this many rows; each knot is the least-squares line through the path's
  // row means within one knot spacing of it (triangular weights), read at the knot.
  int knot_spacing = 12;
  // Slopes between knots and at knots lie in [1 / max_speed, max_speed].
  double max_speed = 4.0;
  bool end_fixed = true;  // the last knot is the path's last cell (false for an open end)
};

// The path as a monotone C¹ curve: for every row 0..last row of the path, a fractional
// column. The path's staircase (several columns in a row, several rows in a column) is
// first read as each row's mean column; the knots are fitted to those, then joined by a
// Fritsch–Carlson monotone cubic, which cannot overshoot between knots (a plain cubic
// spline can, and would play frames backwards). The first value is 0; the values increase
// strictly.
std::vector<double> fit_warp_curve(std::span<const std::array<int, 2>> path, const CurveFit& fit);

// The Fritsch–Carlson curve through knots (x strictly increasing, y non-decreasing), with
// tangents at most `max_slope`, read at x (clamped to the knots' range).
class MonotoneCubic {
 public:
  MonotoneCubic(std::vector<double> x, std::vector<double> y, double max_slope);
  double operator()(double x) const;

 private:
  std::vector<double> x_, y_, tangent_;
};

}  // namespace kinema
