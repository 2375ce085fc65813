#include "kinema/render/camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "kinema/base/error.h"
#include "kinema/base/number_format.h"
#include "smoothing.h"

namespace kinema::render {

void CameraOptions::validate() const {
  const auto text = [](double value) {
    std::string out;
    append_number(out, value);
    return out;
  };
  const auto check = [&](double value, double lo, double hi, const char* subject) {
    if (!(value >= lo && value <= hi))
      throw InputError(
          "expected a number from " + text(lo) + " to " + text(hi) + ", not " + text(value),
          subject);
  };
  if (azimuth_deg && !std::isfinite(*azimuth_deg))
    throw InputError("expected a finite number, not " + text(*azimuth_deg), "azimuth");
  if (elevation_deg) check(*elevation_deg, min_elevation_deg, max_elevation_deg, "elevation");
  check(fov_deg, min_fov_deg, max_fov_deg, "fov");
  if (distance && !(*distance > 0 && std::isfinite(*distance)))
    throw InputError("expected a number more than 0, not " + text(*distance), "distance");
}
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

double azimuth_deg_of(const Eigen::Vector3d& to_eye, const Eigen::Vector3d& up) {
  return azimuth_of(to_eye, up);
}

double default_azimuth_deg(const Eigen::Vector3d& first_root, const Eigen::Vector3d& last_root,
                           const Eigen::Vector3d& up, double figure_height) {
  return view_azimuth_deg(CameraView::side,
                          travel_direction(first_root, last_root, up, figure_height), up);
}

double view_azimuth_deg(CameraView view, const std::optional<Eigen::Vector3d>& forward,
                        const Eigen::Vector3d& up) {
  if (view == CameraView::side) {
    if (!forward) return 30.0;
    const Eigen::Vector3d left = up.cross(*forward);
    return azimuth_of(std::cos(30 * degrees) * left + std::sin(30 * degrees) * *forward, up);
  }
  // Facing no way, the azimuth-0 axis: CMU's rest pose faces it (+Z, its left hip at +X).
  Eigen::Vector3d ahead, unused;
  azimuth_axes(up, ahead, unused);
  if (forward) ahead = *forward;
  // Screen right is up × the direction to the eye (camera.h's screen_up), so from the
  // figure's right side (forward × up) it is the way it faces.
  return azimuth_of(view == CameraView::front ? ahead : ahead.cross(up), up);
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
  // The first bone whose joints are framed: 1 leaves out a helper root that never moves
  // while the figure walks away from it (camera.cpp's followed_joint).
  std::size_t first_bone = 0;
};

// Calls `visit` with every joint of every frame f from bone v.first_bone on, relative to
// targets[f].
template <typename Visit>
void for_each_joint_around(const PoseAt& pose_at, const std::vector<Eigen::Vector3d>& targets,
                           const ViewFrame& v, Visit visit) {
  for (int f = 0; f < int(targets.size()); ++f) {
    const Eigen::Vector3d& target = targets[std::size_t(f)];
    const Pose& pose = pose_at(f);
    for (const auto* points : {&pose.tip, &pose.start})
      for (std::size_t i = v.first_bone; i < points->size(); ++i)
        visit(Eigen::Vector3d((*points)[i] - target));
  }
}

// The half height an orthographic view needs so that every joint of frame f, seen around
// targets[f], lies inside it (with the same margin as the perspective fit).
double fit_half_height(const PoseAt& pose_at, const std::vector<Eigen::Vector3d>& targets,
                       const ViewFrame& v, double pad) {
  const double aspect = v.tan_x / v.tan_y;
  double half = 1e-3;
  for_each_joint_around(pose_at, targets, v, [&](const Eigen::Vector3d& q) {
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
  for_each_joint_around(pose_at, targets, v, [&](const Eigen::Vector3d& q) {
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
    const std::vector<Eigen::Vector3d>& tips = pose_at(f).tip;
    for (std::size_t i = v.first_bone; i < tips.size(); ++i) {
      const Eigen::Vector3d q = tips[i] - target;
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

namespace {

// What camera_path learns of a clip in one pass over its frames.
struct Survey {
  double extent = 0.0;                // the tallest the figure gets above the floor
  Bounds box;                         // around every bone tip of every frame
  std::vector<Eigen::Vector3d> root;  // the root's tip at every frame
  double root_wander = 0.0;           // how far the root gets from where it starts
  // The body's left-right axis summed over the frames, and the sum of its lengths.
  Eigen::Vector3d left = Eigen::Vector3d::Zero();
  double left_lengths = 0.0;
};

Eigen::Vector3d mean_tip(const Pose& pose, const std::vector<int>& joints) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int j : joints) sum += pose.tip[std::size_t(j)];
  return sum / double(joints.size());
}

Survey survey(int n, const PoseAt& pose_at, const Eigen::Vector3d& up,
              std::span<const double> ground_heights, const CameraSubject& subject) {
  Survey s;
  s.root.resize(std::size_t(n));
  const bool sides = !subject.left.empty() && !subject.right.empty();
  for (int f = 0; f < n; ++f) {
    const Pose& pose = pose_at(f);
    for (const Eigen::Vector3d& tip : pose.tip) {
      s.extent = std::max(s.extent, up.dot(tip) - ground_heights[std::size_t(f)]);
      s.box.extend(tip);
    }
    s.root[std::size_t(f)] = pose.tip[0];
    s.root_wander = std::max(s.root_wander, horizontal(pose.tip[0] - s.root[0], up).norm());
    if (sides) {
      const Eigen::Vector3d left =
          horizontal(mean_tip(pose, subject.left) - mean_tip(pose, subject.right), up);
      s.left += left;
      s.left_lengths += left.norm();
    }
  }
  return s;
}

// The way the figure faces, from its body: its left-right axis (hips and shoulders) crossed
// with up, averaged over the clip, so that neither the gait's sway nor a glance aside turns
// the camera, and a figure stepping backwards, standing or sitting is seen from the front.
// None when the body says nothing: no joints on its sides, or an axis that turns round
// over the clip (its average under a fifth of its length).
std::optional<Eigen::Vector3d> body_forward(const Survey& s, const Eigen::Vector3d& up) {
  if (!(s.left_lengths > 0) || s.left.norm() < 0.2 * s.left_lengths) return std::nullopt;
  return Eigen::Vector3d(s.left.normalized().cross(up).normalized());
}

// The joint the follow camera follows, and whose travel stands in for the body's facing: the
// root, unless the root never moves while a joint below it is moved by translation channels
// of its own (a helper root at the origin, as Bandai Namco's joint_Root, with the hips
// walking below it): then the first such joint that moves, in the skeleton's order (the
// hips). Not the mean of the joints: a hand or a face of many joints (a 173-joint MakeHuman
// skeleton has some 100 there) would pull it, and every raised arm would move the camera;
// and a file whose root moves (CMU's, Mixamo's) keeps exactly the camera it had.
int followed_joint(int n, const PoseAt& pose_at, const Eigen::Vector3d& up, const Survey& s,
                   const CameraSubject& subject, double figure_height) {
  if (s.root_wander > 1e-6 * figure_height || subject.placed.empty()) return 0;
  std::vector<Eigen::Vector3d> first(subject.placed.size());
  std::vector<double> wander(subject.placed.size(), 0.0);
  for (int f = 0; f < n; ++f) {
    const Pose& pose = pose_at(f);
    for (std::size_t k = 0; k < subject.placed.size(); ++k) {
      const Eigen::Vector3d& p = pose.tip[std::size_t(subject.placed[k])];
      if (f == 0) first[k] = p;
      wander[k] = std::max(wander[k], horizontal(p - first[k], up).norm());
    }
  }
  for (std::size_t k = 0; k < wander.size(); ++k)
    if (wander[k] > 1e-3 * figure_height) return subject.placed[k];
  return 0;
}

// Joint `joint`'s tip at every frame.
std::vector<Eigen::Vector3d> joint_path(int n, const PoseAt& pose_at, int joint) {
  std::vector<Eigen::Vector3d> path(static_cast<std::size_t>(n));
  for (int f = 0; f < n; ++f) path[std::size_t(f)] = pose_at(f).tip[std::size_t(joint)];
  return path;
}

// Where the camera aims at each of the `n` frames: the --look-at joint, or the figure (the
// followed joint's path `centre`, or the survey's box) at a fixed height above the floor.
std::vector<Eigen::Vector3d> camera_targets(int n, const PoseAt& pose_at, const Eigen::Vector3d& up,
                                            std::span<const double> ground_heights,
                                            double frames_per_second, const CameraOptions& options,
                                            const CameraSubject& subject, const Survey& s,
                                            const std::vector<Eigen::Vector3d>& centre) {
  std::vector<Eigen::Vector3d> targets(static_cast<std::size_t>(n));
  if (subject.look_at >= 0) {
    // The joint itself, at its own height: a face seen from --distance stays in view.
    if (options.mode == CameraMode::follow) {
      const std::vector<Eigen::Vector3d> aim = joint_path(n, pose_at, subject.look_at);
      targets = gaussian_smooth(std::span<const Eigen::Vector3d>(aim), 0.5 * frames_per_second,
                                SmoothEnds::mirror);
    } else {
      Bounds box;
      for (const Eigen::Vector3d& p : joint_path(n, pose_at, subject.look_at)) box.extend(p);
      std::fill(targets.begin(), targets.end(), Eigen::Vector3d(0.5 * (box.min + box.max)));
    }
  } else if (options.mode == CameraMode::follow) {
    // The target's height above the floor: half the tallest the figure gets, the same for
    // every frame so that the camera does not bob. Its horizontal path: the followed joint's,
    // smoothed by a centred Gaussian (σ = half a second): a walk's side-to-side sway cancels
    // out, and there is no lag as with a causal filter. Mirrored at the ends, so that a
    // figure moving steadily is still centred in the first and last frames, where a window
    // cut short would trail behind a runner.
    std::vector<Eigen::Vector3d> flat(static_cast<std::size_t>(n));
    for (int f = 0; f < n; ++f) flat[std::size_t(f)] = horizontal(centre[std::size_t(f)], up);
    const auto smooth = gaussian_smooth(std::span<const Eigen::Vector3d>(flat),
                                        0.5 * frames_per_second, SmoothEnds::mirror);
    for (int f = 0; f < n; ++f) {
      targets[std::size_t(f)] =
          smooth[std::size_t(f)] + up * (ground_heights[std::size_t(f)] + 0.5 * s.extent);
    }
  } else {
    const Eigen::Vector3d middle =
        horizontal(0.5 * (s.box.min + s.box.max), up) + up * (ground_heights[0] + 0.5 * s.extent);
    std::fill(targets.begin(), targets.end(), middle);
  }
  return targets;
}

// The view's axes and lens for a camera looking from `azimuth` and `elevation` (degrees).
ViewFrame view_frame(const Eigen::Vector3d& up, double azimuth, double elevation, double aspect,
                     const CameraOptions& options, int followed) {
  ViewFrame v;
  v.back = view_direction(up, azimuth, elevation);
  v.right = up.cross(view_direction(up, azimuth, 0.0)).normalized();
  v.screen_up = screen_up(up, azimuth, v.back);
  v.tan_y = std::tan(0.5 * options.fov_deg * degrees) * view_margin;
  v.tan_x = v.tan_y * aspect;
  v.orthographic = options.orthographic;
  v.first_bone = followed == 0 ? 0 : 1;
  return v;
}

}  // namespace

CameraPath camera_path(int frame_count, const PoseAt& pose_at, const Eigen::Vector3d& up,
                       std::span<const double> ground_heights, double figure_height,
                       double frames_per_second, double aspect, double pad,
                       const CameraOptions& options, const CameraSubject& subject) {
  const int n = frame_count;
  CameraPath path;
  if (n == 0) return path;

  Survey s = survey(n, pose_at, up, ground_heights, subject);
  const int followed = followed_joint(n, pose_at, up, s, subject, figure_height);
  std::vector<Eigen::Vector3d> centre =
      followed == 0 ? std::move(s.root) : joint_path(n, pose_at, followed);
  s.root = {};
  const bool look_at = subject.look_at >= 0;

  std::vector<Eigen::Vector3d>& targets = path.targets;
  targets = camera_targets(n, pose_at, up, ground_heights, frames_per_second, options, subject, s,
                           centre);

  // The way the figure faces: its body's, else its travel from the first frame to the last
  // (none when it stays put, or in a clip of one frame).
  std::optional<Eigen::Vector3d> forward = body_forward(s, up);
  if (!forward && n > 1)
    forward = travel_direction(centre.front(), centre.back(), up, figure_height);
  centre = {};
  const double azimuth =
      options.azimuth_deg ? *options.azimuth_deg : view_azimuth_deg(options.view, forward, up);
  const double elevation =
      options.elevation_deg ? *options.elevation_deg : view_elevation_deg(options.view);
  const ViewFrame v = view_frame(up, azimuth, elevation, aspect, options, followed);

  // Orthographic: the eye where the perspective fit would put it, a figure height further
  // back, so that everything is well in front of it; the view's size is fitted instead.
  const auto fit = [&] {
    return fit_distance(pose_at, targets, v, pad) + (v.orthographic ? figure_height : 0.0);
  };
  double distance = options.distance ? *options.distance : fit();
  if (options.mode == CameraMode::fixed && !look_at) {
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
