#include "kinema/render/clip.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "kinema/image.h"

namespace kinema::render {
namespace {

// The rest pose: every channel zero.
Bounds rest_bounds(const Skeleton& skeleton) {
  const std::size_t n = skeleton.bones.size();
  std::vector<double> channels(std::size_t(skeleton.channel_count), 0.0);
  std::vector<Eigen::Matrix3d> rotation(n);
  std::vector<Eigen::Vector3d> start(n), tip(n);
  forward_kinematics(skeleton, channels, rotation, start, tip);
  Bounds box;
  for (const auto& p : tip) box.extend(p);
  for (const auto& p : start) box.extend(p);
  return box;
}

// 1, 2 or 5 times a power of ten, the largest not above `limit`.
double nice_step(double limit) {
  const double power = std::pow(10.0, std::floor(std::log10(limit)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * power <= limit) return m * power;
  }
  return power;
}

// A centred Gaussian moving average; the window is cut at the ends and renormalised.
std::vector<double> gaussian_smooth(const std::vector<double>& values, double sigma) {
  sigma = std::max(sigma, 1.0);
  const int n = int(values.size()), reach = int(std::ceil(3.0 * sigma));
  std::vector<double> out(values.size());
  for (int i = 0; i < n; ++i) {
    double sum = 0.0, weight = 0.0;
    for (int j = std::max(0, i - reach); j <= std::min(n - 1, i + reach); ++j) {
      const double w = std::exp(-0.5 * (j - i) * (j - i) / (sigma * sigma));
      sum += w * values[std::size_t(j)];
      weight += w;
    }
    out[std::size_t(i)] = sum / weight;
  }
  return out;
}

}  // namespace

Axis detect_up_axis(const Skeleton& skeleton) {
  const Bounds box = rest_bounds(skeleton);
  const Eigen::Vector3d extent = box.max - box.min;
  return extent.z() > 2.0 * extent.y() ? Axis::z : Axis::y;
}

ClipView::ClipView(const Skeleton& skeleton, const Motion& motion, const ClipOptions& options)
    : options_(options),
      first_frame_(motion.first_frame),
      frames_per_second_(motion.frames_per_second),
      poses_(forward_kinematics(skeleton, motion)),
      sides_(body_sides(skeleton)),
      joints_(joint_at_tip(skeleton)) {
  const Axis up_axis = options.up ? *options.up : detect_up_axis(skeleton);
  up_ = Eigen::Vector3d::Unit(int(up_axis));

  const Bounds rest = rest_bounds(skeleton);
  figure_height_ = up_.dot(rest.max - rest.min);
  if (!(figure_height_ > 1e-9)) {
    const Bounds all = bounds(poses_);
    figure_height_ = std::max(up_.dot(all.max - all.min), 1.0);
  }
  bone_radius_ = options.figure.bone_radius > 0 ? options.figure.bone_radius
                                                : default_bone_radius(figure_height_);

  // The floor: under the lowest surface of any body, so that the feet touch it. Some
  // captures drift (CMU 07_05's floor rises by 15% of the body height over the clip), so
  // the follow camera, which sees a second or two at a time, keeps the floor under the
  // nearby footfalls: the lowest point within 0.6 s either side (a foot is planted in
  // every half gait cycle), smoothed. The fixed camera uses the lowest point of all.
  const int n = frame_count();
  std::vector<double> lowest(static_cast<std::size_t>(n), 1e300);
  const Eigen::Vector3f up_f = up_.cast<float>();
  for (int f = 0; f < n; ++f) {
    double& low = lowest[std::size_t(f)];
    for (const Capsule& c : figure(f, options.figure).capsules) {
      low =
          std::min({low, double(up_f.dot(c.start)) - c.radius, double(up_f.dot(c.end)) - c.radius});
    }
  }
  const double global_lowest = n ? *std::min_element(lowest.begin(), lowest.end()) : 0.0;
  ground_heights_.assign(static_cast<std::size_t>(n), global_lowest);
  if (options.camera.mode == CameraMode::follow && n > 0) {
    const int reach = std::max(1, int(std::lround(0.6 * frames_per_second_)));
    std::vector<double> envelope(lowest.size());
    for (int f = 0; f < n; ++f) {
      const auto first = lowest.begin() + std::max(0, f - reach);
      const auto last = lowest.begin() + std::min(n, f + reach + 1);
      envelope[std::size_t(f)] = *std::min_element(first, last);
    }
    ground_heights_ = gaussian_smooth(envelope, 0.25 * frames_per_second_);
  }

  const Bounds all = bounds(poses_);
  const Eigen::Vector3d centre = 0.5 * (all.min + all.max);
  fixed_ground_centre_ = centre - up_ * up_.dot(centre) + up_ * global_lowest;
  const Eigen::Vector3d half = 0.5 * (all.max - all.min);
  const double half_diagonal = (half - up_ * up_.dot(half)).norm();
  fixed_fade_radius_ = std::max(3.0 * figure_height_, half_diagonal + 1.5 * figure_height_);

  cameras_ = camera_path(poses_, up_, ground_heights_, figure_height_, frames_per_second_,
                         double(options.width) / options.height,
                         bone_radius_ * options.figure.joint_radius_scale, options.camera);
}

Figure ClipView::figure(int frame_index, const FigureStyle& style) const {
  return make_figure(poses_.starts(frame_index), poses_.tips(frame_index), sides_, joints_, style,
                     bone_radius_);
}

Scene ClipView::scene(int frame_index) const {
  Scene scene;
  scene.width = options_.width;
  scene.height = options_.height;
  scene.background = options_.background;
  scene.transparent = options_.transparent;
  scene.camera = camera(frame_index);
  if (options_.ground) {
    Ground ground;
    ground.up = up_;
    if (options_.camera.mode == CameraMode::follow) {
      // The floor's visible patch travels with the camera; its lines stay put.
      const Eigen::Vector3d& target = scene.camera.target;
      ground.centre = target - up_ * up_.dot(target) + up_ * ground_height(frame_index);
      ground.fade_radius = 3.0 * figure_height_;
    } else {
      ground.centre = fixed_ground_centre_;
      ground.fade_radius = fixed_fade_radius_;
    }
    ground.grid_spacing = nice_step(figure_height_ / 3.0);
    scene.ground = ground;
  }
  scene.figures.push_back(figure(frame_index, options_.figure));
  return scene;
}

std::string ClipView::label(int frame_index) const {
  char text[64];
  std::snprintf(text, sizeof text, "frame %d   %.3f s", frame_number(frame_index),
                frame_index / frames_per_second_);
  return text;
}

OIIO::ImageBuf render_frame(Renderer& renderer, const ClipView& clip, int frame_index) {
  const Pixels pixels = renderer.render(clip.scene(frame_index));
  OIIO::ImageBuf image = to_image_buf(pixels, clip.options().transparent ? 4 : 3);
  if (clip.options().label) {
    // On a transparent background the text is dark, as for a light page.
    const double behind = clip.options().transparent ? 1.0 : luminance(clip.options().background);
    draw_label(image, clip.label(frame_index), behind);
  }
  return image;
}

}  // namespace kinema::render
