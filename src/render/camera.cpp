#include "kinema/render/camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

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

// The root's horizontal path smoothed by a centred Gaussian (σ = half a second): a walk's
// side-to-side sway and its bob cancel out, and there is no lag as with a causal filter.
std::vector<Eigen::Vector3d> smoothed_root(const Poses& poses, const Eigen::Vector3d& up,
                                           double frames_per_second) {
  const int n = poses.frame_count();
  const double sigma = std::max(1.0, 0.5 * frames_per_second);
  const int reach = int(std::ceil(3.0 * sigma));
  std::vector<Eigen::Vector3d> root(static_cast<std::size_t>(n)), smooth(root.size());
  for (int f = 0; f < n; ++f) root[std::size_t(f)] = horizontal(poses.tips(f)[0], up);
  for (int f = 0; f < n; ++f) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double weight = 0.0;
    for (int g = std::max(0, f - reach); g <= std::min(n - 1, f + reach); ++g) {
      const double w = std::exp(-0.5 * (g - f) * (g - f) / (sigma * sigma));
      sum += w * root[std::size_t(g)];
      weight += w;
    }
    smooth[std::size_t(f)] = sum / weight;
  }
  return smooth;
}

}  // namespace

Eigen::Vector3d view_direction(const Eigen::Vector3d& up, double azimuth_deg, double elevation_deg) {
  Eigen::Vector3d zero, ninety;
  azimuth_axes(up, zero, ninety);
  const double a = azimuth_deg * degrees, e = elevation_deg * degrees;
  return (std::cos(e) * (std::cos(a) * zero + std::sin(a) * ninety) + std::sin(e) * up)
      .normalized();
}

double default_azimuth_deg(const Poses& poses, const Eigen::Vector3d& up, double figure_height) {
  const int n = poses.frame_count();
  if (n < 2) return 30.0;
  const Eigen::Vector3d travel = horizontal(poses.tips(n - 1)[0] - poses.tips(0)[0], up);
  if (travel.norm() < 0.3 * figure_height) return 30.0;
  const Eigen::Vector3d forward = travel.normalized();
  const Eigen::Vector3d left = up.cross(forward);
  const Eigen::Vector3d eye = std::cos(30 * degrees) * left + std::sin(30 * degrees) * forward;
  Eigen::Vector3d zero, ninety;
  azimuth_axes(up, zero, ninety);
  return std::atan2(eye.dot(ninety), eye.dot(zero)) / degrees;
}

std::vector<Camera> camera_path(const Poses& poses, const Eigen::Vector3d& up,
                                double ground_height, double figure_height,
                                double frames_per_second, double aspect, double pad,
                                const CameraOptions& options) {
  const int n = poses.frame_count();
  std::vector<Camera> cameras(static_cast<std::size_t>(n));
  if (n == 0) return cameras;

  // Height of the target: halfway between the floor and the highest point of the clip,
  // the same for every frame so that the camera does not bob.
  double top = -1e300;
  Bounds box;
  for (const Eigen::Vector3d& tip : poses.tip) {
    top = std::max(top, up.dot(tip));
    box.extend(tip);
  }
  const double target_height = 0.5 * (ground_height + top);

  std::vector<Eigen::Vector3d> targets(static_cast<std::size_t>(n));
  if (options.mode == CameraMode::follow) {
    const auto path = smoothed_root(poses, up, frames_per_second);
    for (int f = 0; f < n; ++f) targets[std::size_t(f)] = path[std::size_t(f)] + up * target_height;
  } else {
    const Eigen::Vector3d centre = horizontal(0.5 * (box.min + box.max), up) + up * target_height;
    std::fill(targets.begin(), targets.end(), centre);
  }

  const double azimuth = options.azimuth_deg ? *options.azimuth_deg
                                             : default_azimuth_deg(poses, up, figure_height);
  const Eigen::Vector3d back = view_direction(up, azimuth, options.elevation_deg);
  const Eigen::Vector3d right = (-back).cross(up).normalized();
  const Eigen::Vector3d screen_up = right.cross(-back);

  double distance = 0.0;
  if (options.distance) {
    distance = *options.distance;
  } else {
    // The nearest eye from which every joint of every frame (fixed: of the whole clip,
    // around one target) lies inside the view, with a margin.
    const double tan_y = std::tan(0.5 * options.fov_deg * degrees) * 0.88;
    const double tan_x = tan_y * aspect;
    for (int f = 0; f < n; ++f) {
      const Eigen::Vector3d& target = targets[std::size_t(f)];
      for (const auto& points : {poses.tips(f), poses.starts(f)}) {
        for (const Eigen::Vector3d& p : points) {
          const Eigen::Vector3d q = p - target;
          const double z = q.dot(back);
          distance = std::max({distance, z + (std::abs(q.dot(right)) + pad) / tan_x,
                               z + (std::abs(q.dot(screen_up)) + pad) / tan_y});
        }
      }
    }
    distance = std::max(distance, 1e-3);
  }

  for (int f = 0; f < n; ++f) {
    Camera& camera = cameras[std::size_t(f)];
    camera.target = targets[std::size_t(f)];
    camera.eye = camera.target + back * distance;
    camera.up = up;
    camera.fov_y_deg = options.fov_deg;
    camera.near_distance = 0.02 * distance;
    camera.far_distance = 10.0 * distance + 10.0 * figure_height;
  }
  return cameras;
}

}  // namespace kinema::render
