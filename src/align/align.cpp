#include "kinema/align/align.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "kinema/base/error.h"
#include "kinema/base/number_format.h"
#include "kinema/base/text.h"
#include "kinema/mocap/body_side.h"
#include "kinema/mocap/kinematics.h"

namespace kinema {

namespace {

// Seconds in a message: three digits say enough.
std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

bool has_word(std::string_view name, std::initializer_list<std::string_view> words) {
  const std::string s = lowercase(name);
  return std::any_of(words.begin(), words.end(),
                     [&](std::string_view w) { return s.find(w) != std::string::npos; });
}

// The words of arm and leg joints across CMU's ASF, BVH exporters (Mixamo, MotionBuilder,
// Blender's rigs) and the joint-position chains (t2m, SMPL, H3.6M).
bool arm_name(std::string_view name) {
  return has_word(name, {"arm", "shoulder", "shldr", "collar", "clavicle", "humerus", "radius",
                         "elbow", "wrist", "hand", "finger", "thumb"});
}
bool leg_name(std::string_view name) {
  return has_word(
      name, {"leg", "thigh", "femur", "tibia", "knee", "shin", "ankle", "foot", "toe", "hip"});
}

}  // namespace

void AlignOptions::validate() const {
  if (!(std::isfinite(velocity_weight) && velocity_weight >= 0))
    throw InputError("the velocity weight must be 0 or more", "velocity_weight");
  if (window_seconds && !(std::isfinite(*window_seconds) && *window_seconds >= 0))
    throw InputError("the window must be 0 seconds or more", "window");
  if (!(std::isfinite(max_speed) && max_speed >= 1 && max_speed <= 100))
    throw InputError("the largest speed must be 1 to 100", "max_speed");
  if (!(std::isfinite(smoothing_seconds) && smoothing_seconds > 0 && smoothing_seconds <= 10))
    throw InputError("the smoothing must be more than 0 and at most 10 seconds", "smoothing");
}

std::vector<std::pair<std::string, std::string>> align_presets() {
  return {{"body", "every joint but the root"},
          {"arms", "the left and right arm joints (shoulder to fingers)"},
          {"legs", "the left and right leg joints (hip to toes)"}};
}

std::vector<int> select_joints(const Skeleton& skeleton,
                               const std::vector<std::string>& selection) {
  const std::vector<BodySide> sides = body_sides(skeleton);
  std::set<int> chosen;
  const std::vector<std::string> names =
      selection.empty() ? std::vector<std::string>{"body"} : selection;
  for (const std::string& name : names) {
    const std::string key = lowercase(name);
    const int bones = int(skeleton.bones.size());
    if (key == "body" || key == "arms" || key == "legs") {
      for (int b = 0; b < bones; ++b) {
        const Bone& bone = skeleton.bones[std::size_t(b)];
        const bool sided = sides[std::size_t(b)] != BodySide::centre;
        if (bone.parent < 0) continue;
        if (key == "body" || (sided && (key == "arms" ? arm_name(bone.name) : leg_name(bone.name))))
          chosen.insert(b);
      }
      continue;
    }
    const int b = skeleton.find_bone(name);
    if (b < 0)
      throw InputError(
          "no joint " + quote(name) + " in the skeleton (give joint names or body, arms, legs)",
          "joints");
    chosen.insert(b);
  }
  if (chosen.empty())
    throw InputError("the joint selection " + quote(names.front()) +
                         " selects no joint: choose other joints or a preset (body, arms, legs)",
                     "joints");
  return {chosen.begin(), chosen.end()};
}

namespace {

// The left and right bones whose tips tell where the figure faces: a left and a right
// child of one parent (the hips under the root), the one nearest a root. None: use the
// root's rotation.
std::optional<std::array<int, 2>> facing_bones(const Skeleton& skeleton) {
  const std::vector<BodySide> sides = body_sides(skeleton);
  std::vector<int> depth(skeleton.bones.size(), 0);
  std::optional<std::array<int, 2>> best;
  int best_depth = 1 << 30;
  for (std::size_t b = 0; b < skeleton.bones.size(); ++b) {
    const int parent = skeleton.bones[b].parent;
    depth[b] = parent < 0 ? 0 : depth[std::size_t(parent)] + 1;
    if (sides[b] != BodySide::left || depth[b] >= best_depth) continue;
    for (std::size_t r = 0; r < skeleton.bones.size(); ++r)
      if (skeleton.bones[r].parent == parent && sides[r] == BodySide::right) {
        best = std::array<int, 2>{int(b), int(r)};
        best_depth = depth[b];
        break;
      }
  }
  return best;
}

// The figure's height: standing at rest, or for joint positions (all at the origin at
// rest) the extent along `up` of the first frame.
double figure_height(const Skeleton& skeleton, const Motion& motion, const Eigen::Vector3d& up) {
  const double rest = rest_height(skeleton, up);
  if (rest > 1e-9) return rest;
  Pose pose;
  forward_kinematics(skeleton, motion.frame(0), pose);
  double lo = 0, hi = 0;
  for (std::size_t b = 0; b < pose.tip.size(); ++b) {
    const double h = pose.tip[b].dot(up);
    lo = b ? std::min(lo, h) : h, hi = b ? std::max(hi, h) : h;
  }
  return hi - lo > 1e-9 ? hi - lo : 1.0;
}

// The unit horizontal vector from the figure's right to its left at this pose.
Eigen::Vector3d across(const Pose& pose, const std::optional<std::array<int, 2>>& sides,
                       const Eigen::Vector3d& up) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (sides) v = pose.tip[std::size_t((*sides)[0])] - pose.tip[std::size_t((*sides)[1])];
  v -= v.dot(up) * up;
  if (v.norm() > 1e-9) return v.normalized();
  // The root's rotation: where it turns the horizontal axis after `up`.
  const Eigen::Vector3d side = up.cross(Eigen::Vector3d::Unit(0)).norm() > 0.5
                                   ? Eigen::Vector3d::Unit(0)
                                   : Eigen::Vector3d::Unit(2);
  for (const Eigen::Vector3d& axis : {side, up.cross(side)}) {
    Eigen::Vector3d turned = pose.rotation[0] * axis;
    turned -= turned.dot(up) * up;
    if (turned.norm() > 1e-6) return turned.normalized();
  }
  return side;
}

}  // namespace

FrameFeatures motion_features(const Skeleton& skeleton, const Motion& motion,
                              const std::vector<int>& joints, double velocity_weight) {
  const Eigen::Vector3d up = Eigen::Vector3d::Unit(int(detect_up_axis(skeleton, motion)));
  const int frames = motion.frame_count();
  const int positions = 3 * int(joints.size());
  const bool velocity = velocity_weight > 0;
  FrameFeatures features;
  features.frames = frames;
  features.size = positions * (velocity ? 2 : 1);
  features.values.assign(std::size_t(frames) * std::size_t(features.size), 0.0f);
  if (frames == 0) return features;
  const double height = figure_height(skeleton, motion, up);
  const std::optional<std::array<int, 2>> sides = facing_bones(skeleton);
  Pose pose;
  for (int f = 0; f < frames; ++f) {
    forward_kinematics(skeleton, motion.frame(f), pose);
    const Eigen::Vector3d a = across(pose, sides, up), forward = up.cross(a);
    Eigen::Matrix3d to_root;
    to_root << a.transpose(), up.transpose(), forward.transpose();
    float* out = features.values.data() + std::size_t(f) * std::size_t(features.size);
    for (std::size_t k = 0; k < joints.size(); ++k) {
      const Eigen::Vector3d p = to_root * (pose.tip[std::size_t(joints[k])] - pose.tip[0]) / height;
      for (int c = 0; c < 3; ++c) out[3 * k + std::size_t(c)] = float(p[c]);
    }
  }
  if (!velocity) return features;
  // Central differences (one-sided at the ends), in heights per second.
  const double scale = std::sqrt(velocity_weight) * motion.frames_per_second;
  for (int f = 0; f < frames; ++f) {
    const int a = std::max(0, f - 1), b = std::min(frames - 1, f + 1);
    const std::span<const float> pa = features.frame(a), pb = features.frame(b);
    float* out = features.values.data() + std::size_t(f) * std::size_t(features.size);
    for (int c = 0; c < positions; ++c)
      out[positions + c] =
          b > a ? float((pb[std::size_t(c)] - pa[std::size_t(c)]) * scale / (b - a)) : 0.0f;
  }
  return features;
}

namespace {

// The selected joints of `reference` found by name in `motion`, as two lists of bones.
std::array<std::vector<int>, 2> shared_joints(const Skeleton& reference, const Skeleton& motion,
                                              const std::vector<std::string>& selection) {
  bool any_shared = false;
  for (const Bone& bone : reference.bones) any_shared |= motion.find_bone(bone.name) >= 0;
  if (!any_shared)
    throw InputError(
        "the two skeletons share no joint name: align motions whose joints are named alike",
        "joints");
  std::array<std::vector<int>, 2> joints;
  for (int b : select_joints(reference, selection)) {
    const int other = motion.find_bone(reference.bones[std::size_t(b)].name);
    if (other < 0) continue;
    joints[0].push_back(b);
    joints[1].push_back(other);
  }
  if (joints[0].empty())
    throw InputError("no joint of the selection is in both skeletons: choose joints both have",
                     "joints");
  return joints;
}

Motion at_rate(const Skeleton& skeleton, const Motion& motion, double rate) {
  if (motion.frames_per_second == rate) return motion;
  return warp_motion(skeleton, motion, fps_warp(motion, rate));
}

DistanceMap distance_map(const FrameFeatures& a, const FrameFeatures& b, int cells) {
  DistanceMap map;
  map.rows = std::min(a.frames, cells);
  map.cols = std::min(b.frames, cells);
  map.step_rows = map.rows > 1 ? double(a.frames - 1) / (map.rows - 1) : 1.0;
  map.step_cols = map.cols > 1 ? double(b.frames - 1) / (map.cols - 1) : 1.0;
  map.values.resize(std::size_t(map.rows) * std::size_t(map.cols));
  for (int r = 0; r < map.rows; ++r)
    for (int c = 0; c < map.cols; ++c)
      map.values[std::size_t(r) * std::size_t(map.cols) + std::size_t(c)] =
          float(frame_distance(a.frame(int(std::lround(r * map.step_rows))),
                               b.frame(int(std::lround(c * map.step_cols)))));
  return map;
}

// The fitted curve (rows of the common rate) read at fractional row x, linear between rows.
double curve_at(const std::vector<double>& curve, double x) {
  const double last = double(curve.size() - 1);
  x = std::clamp(x, 0.0, last);
  const std::size_t i = std::size_t(std::floor(x));
  if (i + 1 >= curve.size()) return curve.back();
  return curve[i] + (x - double(i)) * (curve[i + 1] - curve[i]);
}

}  // namespace

Alignment align_clips(const Clip& reference, const Clip& motion, const AlignOptions& options) {
  options.validate();
  if (reference.motion.frame_count() < 2 || motion.motion.frame_count() < 2)
    throw InputError("both motions need two frames or more to align", "motion");
  const auto joints = shared_joints(reference.skeleton, motion.skeleton, options.joints);
  Alignment result;
  for (int b : joints[0]) result.joints.push_back(reference.skeleton.bones[std::size_t(b)].name);
  const double rate = std::max(reference.motion.frames_per_second, motion.motion.frames_per_second);
  result.common_frames_per_second = rate;
  const FrameFeatures a =
      motion_features(reference.skeleton, at_rate(reference.skeleton, reference.motion, rate),
                      joints[0], options.velocity_weight);
  const FrameFeatures b =
      motion_features(motion.skeleton, at_rate(motion.skeleton, motion.motion, rate), joints[1],
                      options.velocity_weight);
  const int n = a.frames, m = b.frames;
  const double window =
      options.window_seconds ? *options.window_seconds * rate : 0.1 * std::max(n, m);
  result.window_frames = int(std::lround(std::min(window, double(std::max(n, m)))));
  const double slope = options.open_end ? 1.0 : double(m - 1) / double(n - 1);
  const DtwBand band = sakoe_chiba_band(n, m, result.window_frames, slope);
  // A byte a cell: two hours at 120 frames/s with a band of a tenth would want 100 GB.
  if (band.cells() > max_band_cells)
    throw InputError("the band would hold " + std::to_string(band.cells()) + " frame pairs, over " +
                         std::to_string(max_band_cells) + ": narrow the window (it is " +
                         number_text(result.window_frames / rate) + " s)",
                     "window");
  DtwPath path = banded_dtw(a, b, band, options.open_end);
  if (!path.reached)
    throw InputError("a window of " + number_text(result.window_frames / rate) +
                         " s is too narrow to join the two motions' ends: widen the window "
                         "(try " +
                         number_text(std::max(2.0 * result.window_frames, 2.0) / rate) + " s)",
                     "window");
  result.cost = path.cost;
  result.path = std::move(path.cells);
  for (const auto& [i, j] : result.path) {
    const bool edge =
        (j == band.lo[std::size_t(i)] && j > 0) || (j == band.hi[std::size_t(i)] && j < m - 1);
    if (edge && result.window_frames < std::max(n, m)) {
      result.band_edge_at = int(std::lround(i / (rate / reference.motion.frames_per_second)));
      break;
    }
  }
  CurveFit fit;
  fit.knot_spacing = std::max(1, int(std::lround(options.smoothing_seconds * rate)));
  fit.max_speed = options.max_speed;
  fit.end_fixed = !options.open_end;
  const std::vector<double> curve = fit_warp_curve(result.path, fit);
  // Back to each motion's own frames: reference frame r is row r · rate / its rate.
  const double to_row = rate / reference.motion.frames_per_second;
  const double to_motion = motion.motion.frames_per_second / rate;
  const double last_motion = motion.motion.frame_count() - 1;
  const double last_row = double(curve.size() - 1);
  for (int r = 0; r < reference.motion.frame_count() && r * to_row <= last_row + 1e-9; ++r)
    result.motion_frames.push_back(std::min(curve_at(curve, r * to_row) * to_motion, last_motion));
  result.map = distance_map(a, b, 240);
  return result;
}

WarpCurve alignment_warp(const Alignment& alignment, const Motion& reference) {
  std::vector<WarpKnot> knots;
  for (std::size_t r = 0; r < alignment.motion_frames.size(); ++r)
    if (knots.empty() || alignment.motion_frames[r] > knots.back().old_frame)
      knots.push_back({double(r), alignment.motion_frames[r], false});
  return WarpCurve(std::move(knots), reference.frames_per_second);
}

}  // namespace kinema
