// Cameras for a whole clip: where the eye is at every frame.
//
// Angles: the camera sits at `azimuth` around the up axis and `elevation` above the
// ground plane, looking at its target. Azimuth 0 is on the + side of the axis after the
// up axis (Y-up: +Z, Z-up: +X), 90 on the + side of the one after that (Y-up: +X).
#pragma once

#include <Eigen/Core>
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

// The default azimuth: three-quarters from the front of the root's overall travel (the
// figure's left side, 30° towards where it goes); 30° when it does not travel.
double default_azimuth_deg(const Poses& poses, const Eigen::Vector3d& up, double figure_height);

// One camera per frame. `ground_heights` is the floor's height along `up` at each frame;
// `pad` is how far bodies reach beyond the bone tips (the joint radius); `aspect` is
// width / height.
std::vector<Camera> camera_path(const Poses& poses, const Eigen::Vector3d& up,
                                std::span<const double> ground_heights, double figure_height,
                                double frames_per_second, double aspect, double pad,
                                const CameraOptions& options);

}  // namespace kinema::render
