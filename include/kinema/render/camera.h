// Cameras for a whole clip: where the eye is at every frame.
//
// Angles: the camera sits at `azimuth` around the up axis and `elevation` above the
// ground plane, looking at its target. Azimuth 0 is on the + side of the axis after the
// up axis (Y-up: +Z, Z-up: +X), 90 on the + side of the one after that (Y-up: +X).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/mocap/kinematics.h"
#include "kinema/render/scene.h"

namespace kinema::render {

enum class CameraMode {
  // looks at the figure (its root, or the first joint that moves when the root stays put:
  // camera.cpp's followed_joint), smoothed over time so that the gait does not shake it
  follow,
  fixed,  // frames every pose of the whole clip once, and never moves
};

// Where the camera looks from, relative to the way the figure faces: its body's left-right
// axis (hips and shoulders) crossed with up, averaged over the clip; when the body says
// nothing (no joint names a side), its travel from the first frame to the last; when it
// does not travel either, the azimuth-0 axis (Y-up: +Z, as CMU's rest pose faces).
enum class CameraView {
  side,   // three-quarters from the front of the figure's left side, a little above
  front,  // ahead of the figure, looking at its face (a walk comes towards the eye)
  top,    // straight down, the way it faces to the right (as in a strip), its left side up
};

// The names options and manifests use ("follow", "fixed"; "side", "front", "top"), both
// ways: from_name gives none for a name that is not one.
const char* to_string(CameraMode mode);
const char* to_string(CameraView view);
std::optional<CameraMode> camera_mode_from_name(std::string_view name);
std::optional<CameraView> camera_view_from_name(std::string_view name);

struct CameraOptions {
  static constexpr double default_elevation_deg = 12.0;  // the side and front views'
  // From below to from above; a field of view from a telephoto's to a fisheye's.
  static constexpr double min_elevation_deg = -90.0, max_elevation_deg = 90.0;
  static constexpr double min_fov_deg = 1.0, max_fov_deg = 150.0;

  CameraMode mode = CameraMode::follow;
  CameraView view = CameraView::side;
  std::optional<double> azimuth_deg;    // default: the view's
  std::optional<double> elevation_deg;  // default: the view's (default_elevation_deg; top: 90)
  std::optional<double> distance;       // length units; default: fit the figure in view
  double fov_deg = 35.0;                // vertical field of view (perspective)
  // Parallel rays: sizes do not change with depth, and the view is as high as the figure
  // needs (fov_deg only places the eye).
  bool orthographic = false;
  // The joint to aim at (its name, as `kinema info` lists it) instead of the figure's
  // centre; empty: the centre. The follow camera follows it, at its own height.
  std::string look_at;

  // The angles in range and finite: InputError with the subject "azimuth", "elevation",
  // "fov" or "distance" otherwise.
  void validate() const;
};

// What the camera knows of the figure besides its poses (ClipView works it out).
struct CameraSubject {
  // Joints on the body's left and its right (figure.h's facing_joints), whose axis gives
  // the way it faces; either empty: the body says nothing.
  std::vector<int> left, right;
  // Joints other than roots with translation channels of their own: whom the follow camera
  // follows when the root never moves (camera.cpp's followed_joint).
  std::vector<int> placed;
  int look_at = -1;  // the joint CameraOptions::look_at names; -1: none
};

// The unit vector from the target towards the eye.
Eigen::Vector3d view_direction(const Eigen::Vector3d& up, double azimuth_deg, double elevation_deg);

// The azimuth of the direction `to_eye` (from the target towards the eye): view_direction's
// inverse, for a second camera that looks the way a first one does.
double azimuth_deg_of(const Eigen::Vector3d& to_eye, const Eigen::Vector3d& up);

// Up on screen for a view along `to_eye` (unit) at `azimuth_deg`: `up` made perpendicular
// to the view, tipping over continuously to the far side of the azimuth as the elevation
// reaches ±90° (where `up` itself lies along the view).
Eigen::Vector3d screen_up(const Eigen::Vector3d& up, double azimuth_deg,
                          const Eigen::Vector3d& to_eye);

// The side view's azimuth for a figure facing the root's overall travel from the first frame
// to the last (its left side, 30° towards where it goes); 30° when it does not travel. A
// strip turns its cameras from it, so that the travel reads left to right.
double default_azimuth_deg(const Eigen::Vector3d& first_root, const Eigen::Vector3d& last_root,
                           const Eigen::Vector3d& up, double figure_height);

// The azimuth and elevation of `view` for a figure facing `forward` (horizontal, unit; none:
// it faces no way): side is three-quarters from the front of its left side (30° when it
// faces no way); front looks from ahead; top from above its right side, so that screen
// right is the way it faces (as in a strip) and its left side is up on screen.
double view_azimuth_deg(CameraView view, const std::optional<Eigen::Vector3d>& forward,
                        const Eigen::Vector3d& up);
double view_elevation_deg(CameraView view);

// A clip's frames, one at a time: frame f's pose, worked out on demand (the reference
// stays valid until the next call). The camera's fit looks at every joint of every frame,
// in a few passes over the clip, so that no clip's poses need be kept whole.
using PoseAt = std::function<const Pose&(int frame)>;

// The camera at every frame: its target moves (follow) or stays put (fixed: the same
// target at every frame); its direction, distance and lens stay the same.
struct CameraPath {
  std::vector<Eigen::Vector3d> targets;  // one per frame
  Eigen::Vector3d to_eye = Eigen::Vector3d::UnitZ();
  Camera lens;  // up, field of view, near and far: the same at every frame

  Camera camera(int frame) const {
    Camera c = lens;
    c.target = targets[std::size_t(frame)];
    c.eye = c.target + to_eye;
    return c;
  }
};

// The camera path of a clip of `frame_count` frames. `ground_heights` is the floor's
// height along `up` at each frame; `pad` is how far bodies reach beyond the bone tips (the
// joint radius); `aspect` is width / height.
CameraPath camera_path(int frame_count, const PoseAt& pose_at, const Eigen::Vector3d& up,
                       std::span<const double> ground_heights, double figure_height,
                       double frames_per_second, double aspect, double pad,
                       const CameraOptions& options, const CameraSubject& subject);

}  // namespace kinema::render
