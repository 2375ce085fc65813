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
#include <string_view>
#include <vector>

#include "kinema/mocap/kinematics.h"
#include "kinema/render/scene.h"

namespace kinema::render {

enum class CameraMode {
  follow,  // looks at the root, smoothed over time so that the gait does not shake it
  fixed,   // frames every pose of the whole clip once, and never moves
};

// Where the camera looks from, relative to the root's travel from the first frame to the
// last (a motion that hardly travels is taken to face the azimuth-90 axis, Y-up: +X).
enum class CameraView {
  side,   // three-quarters from the front of the figure's left side, a little above
  front,  // ahead of the figure, looking back along its travel: it walks towards the eye
  top,    // straight down, the travel running left to right (as in a strip), its left side up
};

// The names options and manifests use ("follow", "fixed"; "side", "front", "top"), both
// ways: from_name gives none for a name that is not one.
const char* to_string(CameraMode mode);
const char* to_string(CameraView view);
std::optional<CameraMode> camera_mode_from_name(std::string_view name);
std::optional<CameraView> camera_view_from_name(std::string_view name);

struct CameraOptions {
  static constexpr double default_elevation_deg = 12.0;  // the side and front views'

  CameraMode mode = CameraMode::follow;
  CameraView view = CameraView::side;
  std::optional<double> azimuth_deg;    // default: the view's
  std::optional<double> elevation_deg;  // default: the view's (default_elevation_deg; top: 90)
  std::optional<double> distance;       // length units; default: fit the figure in view
  double fov_deg = 35.0;                // vertical field of view (perspective)
  // Parallel rays: sizes do not change with depth, and the view is as high as the figure
  // needs (fov_deg only places the eye).
  bool orthographic = false;
};

// The unit vector from the target towards the eye.
Eigen::Vector3d view_direction(const Eigen::Vector3d& up, double azimuth_deg, double elevation_deg);

// Up on screen for a view along `to_eye` (unit) at `azimuth_deg`: `up` made perpendicular
// to the view, tipping over continuously to the far side of the azimuth as the elevation
// reaches ±90° (where `up` itself lies along the view).
Eigen::Vector3d screen_up(const Eigen::Vector3d& up, double azimuth_deg,
                          const Eigen::Vector3d& to_eye);

// The default azimuth: three-quarters from the front of the root's overall travel from
// the first frame to the last (the figure's left side, 30° towards where it goes); 30°
// when it does not travel.
double default_azimuth_deg(const Eigen::Vector3d& first_root, const Eigen::Vector3d& last_root,
                           const Eigen::Vector3d& up, double figure_height);

// The azimuth and elevation of `view` for a motion whose root goes from `first_root` to
// `last_root`: side is default_azimuth_deg's; front looks from ahead along the travel; top
// from above the figure's right side, so that screen right is the travel (as in a strip)
// and the figure's left side is up on screen.
double view_azimuth_deg(CameraView view, const Eigen::Vector3d& first_root,
                        const Eigen::Vector3d& last_root, const Eigen::Vector3d& up,
                        double figure_height);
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
                       const CameraOptions& options);

}  // namespace kinema::render
