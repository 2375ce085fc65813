#include "kinema/render/camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "smoothing.h"

namespace kinema::render {
namespace {

constexpr double degrees = std::numbers::pi / 180.0;

int dominant_axis(const Eigen::Vector3d& v) {
  int axis = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(v[i]) > std::abs(v[axis])) axis = i;
  }
  return axis;
}

// The horizontal reference axes for azimuth 0 and 90 (see camera.h).
void azimuth_axes(const Eigen::Vector3d& up, Eigen::Vector3d& zero, Eigen::Vector3d& ninety) {
  const int axis = dominant_axis(up);
  zero = Eigen::Vector3d::Unit((axis + 1) % 3);
  ninety = Eigen::Vector3d::Unit((axis + 2) % 3);
}

Eigen::Vector3d horizontal(const Eigen::Vector3d& v, const Eigen::Vector3d& up) {
  return v - up * up.dot(v);
}

}  // namespace

const char* to_string(CameraMode mode) { return mode == CameraMode::fixed ? "fixed" : "follow"; }

const char* to_string(CameraView view) {
  return view == CameraView::front ? "front" : view == CameraView::top ? "top" : "side";
}

std::optional<CameraMode> camera_mode_from_name(std::string_view name) {
  for (CameraMode mode : {CameraMode::follow, CameraMode::fixed})
    if (name == to_string(mode)) return mode;
  return std::nullopt;
}

std::optional<CameraView> camera_view_from_name(std::string_view name) {
  for (CameraView view : {CameraView::side, CameraView::front, CameraView::top})
    if (name == to_string(view)) return view;
  return std::nullopt;
}

Eigen::Vector3d view_direction(const Eigen::Vector3d& up, double azimuth_deg,
                               double elevation_deg) {
  Eigen::Vector3d zero, ninety;
  azimuth_axes(up, zero, ninety);
  const double a = azimuth_deg * degrees, e = elevation_deg * degrees;
  return (std::cos(e) * (std::cos(a) * zero + std::sin(a) * ninety) + std::sin(e) * up)
      .normalized();
}

Eigen::Vector3d screen_up(const Eigen::Vector3d& up, double azimuth_deg,
                          const Eigen::Vector3d& to_eye) {
  // Screen right is the same at every elevation (up × the azimuth's horizontal direction),
  // so it never degenerates; screen up is perpendicular to it and to the view.
  const Eigen::Vector3d right = up.cross(view_direction(up, azimuth_deg, 0.0)).normalized();
  return right.cross(-to_eye).normalized();
}

namespace {

// The root's overall horizontal travel as a unit vector; none when it moves less than
// 0.3 figure heights.
std::optional<Eigen::Vector3d> travel_direction(const Eigen::Vector3d& first_root,
                                                const Eigen::Vector3d& last_root,
                                                const Eigen::Vector3d& up, double figure_height) {
  const Eigen::Vector3d travel = horizontal(last_root - first_root, up);
  if (travel.norm() < 0.3 * figure_height) return std::nullopt;
  return travel.normalized();
}

double azimuth_of(const Eigen::Vector3d& to_eye, const Eigen::Vector3d& up) {
  Eigen::Vector3d zero, ninety;
  azimuth_axes(up, zero, ninety);
  return std::atan2(to_eye.dot(ninety), to_eye.dot(zero)) / degrees;
}

}  // namespace

double default_azimuth_deg(const Eigen::Vector3d& first_root, const Eigen::Vector3d& last_root,
                           const Eigen::Vector3d& up, double figure_height) {
  const auto forward = travel_direction(first_root, last_root, up, figure_height);
  if (!forward) return 30.0;
  const Eigen::Vector3d left = up.cross(*forward);
  return azimuth_of(std::cos(30 * degrees) * left + std::sin(30 * degrees) * *forward, up);
}

double view_azimuth_deg(CameraView view, const Eigen::Vector3d& first_root,
                        const Eigen::Vector3d& last_root, const Eigen::Vector3d& up,
                        double figure_height) {
  if (view == CameraView::side) {
    return default_azimuth_deg(first_root, last_root, up, figure_height);
  }
  // Without travel, the azimuth-0 axis: CMU's rest pose faces it (+Z, its left hip at +X).
  Eigen::Vector3d forward, unused;
  azimuth_axes(up, forward, unused);
  if (const auto travel = travel_direction(first_root, last_root, up, figure_height)) {
    forward = *travel;
  }
  // Screen right is up × the direction to the eye (camera.h's screen_up), so from the
  // figure's right side (forward × up) it is the travel.
  return azimuth_of(view == CameraView::front ? forward : forward.cross(up), up);
}

double view_elevation_deg(CameraView view) {
  return view == CameraView::top ? 90.0 : CameraOptions::default_elevation_deg;
}

namespace {

// The part of the view's height (and width) the figure may fill.
constexpr double view_margin = 0.88;

struct ViewFrame {
  Eigen::Vector3d back, right, screen_up;
  double tan_x, tan_y;  // half extents of the view at unit distance, margin included
  bool orthographic = false;
};

// Calls `visit` with every joint of every frame f, relative to targets[f].
template <typename Visit>
void for_each_joint_around(const PoseAt& pose_at, const std::vector<Eigen::Vector3d>& targets,
                           Visit visit) {
  for (int f = 0; f < int(targets.size()); ++f) {
    const Eigen::Vector3d& target = targets[std::size_t(f)];
    const Pose& pose = pose_at(f);
    for (const auto* points : {&pose.tip, &pose.start})
      for (const Eigen::Vector3d& p : *points) visit(Eigen::Vector3d(p - target));
  }
}

// The half height an orthographic view needs so that every joint of frame f, seen around
// targets[f], lies inside it (with the same margin as the perspective fit).
double fit_half_height(const PoseAt& pose_at, const std::vector<Eigen::Vector3d>& targets,
                       const ViewFrame& v, double pad) {
  const double aspect = v.tan_x / v.tan_y;
  double half = 1e-3;
  for_each_joint_around(pose_at, targets, [&](const Eigen::Vector3d& q) {
    half = std::max(
        {half, (std::abs(q.dot(v.right)) + pad) / aspect, std::abs(q.dot(v.screen_up)) + pad});
  });
  return half / view_margin;
}

// The nearest distance from which every joint of frame f, seen around targets[f], lies
// inside the view.
double fit_distance(const PoseAt& pose_at, const std::vector<Eigen::Vector3d>& targets,
                    const ViewFrame& v, double pad) {
  double distance = 1e-3;
  for_each_joint_around(pose_at, targets, [&](const Eigen::Vector3d& q) {
    const double z = q.dot(v.back);
    distance = std::max({distance, z + (std::abs(q.dot(v.right)) + pad) / v.tan_x,
                         z + (std::abs(q.dot(v.screen_up)) + pad) / v.tan_y});
  });
  return distance;
}

// Where the middle of everything seen lies, in the camera's right/up directions at the
// target's depth: moving the target by this centres the picture.
Eigen::Vector3d off_centre(int frame_count, const PoseAt& pose_at, const Eigen::Vector3d& target,
                           double distance, const ViewFrame& v) {
  double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
  for (int f = 0; f < frame_count; ++f) {
    for (const Eigen::Vector3d& p : pose_at(f).tip) {
      const Eigen::Vector3d q = p - target;
      // Orthographic: as if at the target's depth, whatever the depth.
      const double depth = v.orthographic ? distance : distance - q.dot(v.back);
      if (depth <= 0) continue;
      const double x = q.dot(v.right) / depth, y = q.dot(v.screen_up) / depth;
      lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x);
      lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
    }
  }
  if (lo_x > hi_x) return Eigen::Vector3d::Zero();
  return distance * (0.5 * (lo_x + hi_x) * v.right + 0.5 * (lo_y + hi_y) * v.screen_up);
}

}  // namespace

CameraPath camera_path(int frame_count, const PoseAt& pose_at, const Eigen::Vector3d& up,
                       std::span<const double> ground_heights, double figure_height,
                       double frames_per_second, double aspect, double pad,
                       const CameraOptions& options) {
  const int n = frame_count;
  CameraPath path;
  if (n == 0) return path;

  // The target's height above the floor: half the tallest the figure gets, the same for
  // every frame so that the camera does not bob.
  double extent = 0.0;
  Bounds box;
  Eigen::Vector3d first_root, last_root;
  std::vector<Eigen::Vector3d> roots(static_cast<std::size_t>(n));  // horizontal
  for (int f = 0; f < n; ++f) {
    const Pose& pose = pose_at(f);
    for (const Eigen::Vector3d& tip : pose.tip) {
      extent = std::max(extent, up.dot(tip) - ground_heights[std::size_t(f)]);
      box.extend(tip);
    }
    if (f == 0) first_root = pose.tip[0];
    if (f == n - 1) last_root = pose.tip[0];
    roots[std::size_t(f)] = horizontal(pose.tip[0], up);
  }

  std::vector<Eigen::Vector3d>& targets = path.targets;
  targets.resize(static_cast<std::size_t>(n));
  if (options.mode == CameraMode::follow) {
    // The root's horizontal path smoothed by a centred Gaussian (σ = half a second): a
    // walk's side-to-side sway cancels out, and there is no lag as with a causal filter.
    // Mirrored at the ends, so that a figure moving steadily is still centred in the first
    // and last frames, where a window cut short would trail behind a runner.
    const auto smooth = gaussian_smooth(std::span<const Eigen::Vector3d>(roots),
                                        0.5 * frames_per_second, SmoothEnds::mirror);
    for (int f = 0; f < n; ++f) {
      targets[std::size_t(f)] =
          smooth[std::size_t(f)] + up * (ground_heights[std::size_t(f)] + 0.5 * extent);
    }
  } else {
    const Eigen::Vector3d centre =
        horizontal(0.5 * (box.min + box.max), up) + up * (ground_heights[0] + 0.5 * extent);
    std::fill(targets.begin(), targets.end(), centre);
  }
  roots = {};

  // One frame has no travel: the view's azimuth as for a motion that stays put.
  const Eigen::Vector3d& travel_end = n < 2 ? first_root : last_root;
  const double azimuth = options.azimuth_deg ? *options.azimuth_deg
                                             : view_azimuth_deg(options.view, first_root,
                                                                travel_end, up, figure_height);
  const double elevation =
      options.elevation_deg ? *options.elevation_deg : view_elevation_deg(options.view);
  ViewFrame v;
  v.back = view_direction(up, azimuth, elevation);
  v.right = up.cross(view_direction(up, azimuth, 0.0)).normalized();
  v.screen_up = screen_up(up, azimuth, v.back);
  v.tan_y = std::tan(0.5 * options.fov_deg * degrees) * view_margin;
  v.tan_x = v.tan_y * aspect;
  v.orthographic = options.orthographic;

  // Orthographic: the eye where the perspective fit would put it, a figure height further
  // back, so that everything is well in front of it; the view's size is fitted instead.
  const auto fit = [&] {
    return fit_distance(pose_at, targets, v, pad) + (v.orthographic ? figure_height : 0.0);
  };
  double distance = options.distance ? *options.distance : fit();
  if (options.mode == CameraMode::fixed) {
    // The box's centre is not the middle of the picture once seen in perspective: centre
    // what is seen, then fit again.
    for (int pass = 0; pass < 2; ++pass) {
      // Evaluated into a value first: given to std::fill as the sum, the expression was
      // evaluated anew for every element after targets[0] had moved, so every frame but
      // the first took the shift twice and sat off centre.
      const Eigen::Vector3d centred = targets[0] + off_centre(n, pose_at, targets[0], distance, v);
      std::fill(targets.begin(), targets.end(), centred);
      if (!options.distance) distance = fit();
    }
  }

  path.to_eye = v.back * distance;
  path.lens.up = up;
  path.lens.screen_up = v.screen_up;
  path.lens.fov_y_deg = options.fov_deg;
  if (v.orthographic) path.lens.ortho_height = 2.0 * fit_half_height(pose_at, targets, v, pad);
  path.lens.near_distance = 0.02 * distance;
  path.lens.far_distance = 10.0 * distance + 10.0 * figure_height;
  return path;
}

}  // namespace kinema::render
