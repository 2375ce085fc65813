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
#include <vector>

#include "kinema/kinematics.h"
#include "kinema/render/scene.h"

namespace kinema::render {

enum class CameraMode {
  follow,  // looks at the root, smoothed over time so that the gait does not shake it
  fixed,   // frames every pose of the whole clip once, and never moves
};

struct CameraOptions {
  CameraMode mode = CameraMode::follow;
  std::optional<double> azimuth_deg;  // default: a three-quarter view of the travel
  double elevation_deg = 12.0;
  std::optional<double> distance;  // length units; default: fit the figure in view
  double fov_deg = 35.0;           // vertical field of view
};

// The unit vector from the target towards the eye.
Eigen::Vector3d view_direction(const Eigen::Vector3d& up, double azimuth_deg, double elevation_deg);

// The default azimuth: three-quarters from the front of the root's overall travel from
// the first frame to the last (the figure's left side, 30° towards where it goes); 30°
// when it does not travel.
double default_azimuth_deg(const Eigen::Vector3d& first_root, const Eigen::Vector3d& last_root,
                           const Eigen::Vector3d& up, double figure_height);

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
