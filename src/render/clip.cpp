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

  // The floor: under the lowest surface of any body in any frame, so the feet touch it.
  ground_height_ = 1e300;
  for (int f = 0; f < frame_count(); ++f) {
    for (const Capsule& c : figure(f, options.figure).capsules) {
      ground_height_ = std::min({ground_height_, double(up_.cast<float>().dot(c.start)) - c.radius,
                                 double(up_.cast<float>().dot(c.end)) - c.radius});
    }
  }
  if (frame_count() == 0) ground_height_ = 0.0;

  const Bounds all = bounds(poses_);
  const Eigen::Vector3d centre = 0.5 * (all.min + all.max);
  fixed_ground_centre_ = centre - up_ * up_.dot(centre) + up_ * ground_height_;
  const Eigen::Vector3d half = 0.5 * (all.max - all.min);
  const double half_diagonal = (half - up_ * up_.dot(half)).norm();
  fixed_fade_radius_ = std::max(3.0 * figure_height_, half_diagonal + 1.5 * figure_height_);

  cameras_ = camera_path(poses_, up_, ground_height_, figure_height_, frames_per_second_,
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
      ground.centre = target - up_ * up_.dot(target) + up_ * ground_height_;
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
