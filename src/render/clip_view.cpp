#include "kinema/render/clip_view.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>

#include "kinema/base/error.h"
#include "kinema/image/image.h"
#include "nice_step.h"
#include "smoothing.h"

namespace kinema::render {
namespace {

// How far from the origin, in figure heights, a figure may reach and still be drawn
// (analyse() says why).
constexpr double max_distance_in_heights = 1e4;

// The middle value (of a copy).
double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + std::ptrdiff_t(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Edits between two names, ignoring case.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::string x = lower(a), y = lower(b);
  std::vector<std::size_t> row(y.size() + 1);
  for (std::size_t j = 0; j <= y.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= x.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= y.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (x[i - 1] != y[j - 1])});
      diagonal = above;
    }
  }
  return row[y.size()];
}

}  // namespace

int find_joint(const Skeleton& skeleton, const std::string& name) {
  if (const int bone = skeleton.find_bone(name); bone >= 0) return bone;
  // Any case, when only one joint has the name so.
  int match = -1, matches = 0;
  for (std::size_t i = 0; i < skeleton.bones.size(); ++i)
    if (lower(skeleton.bones[i].name) == lower(name)) match = int(i), ++matches;
  if (matches == 1) return match;
  std::vector<std::pair<std::size_t, std::string>> nearest;
  for (const Bone& bone : skeleton.bones)
    nearest.emplace_back(edit_distance(name, bone.name), bone.name);
  std::stable_sort(nearest.begin(), nearest.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::string names;
  for (std::size_t i = 0; i < std::min<std::size_t>(4, nearest.size()); ++i)
    names += (i ? ", " : "") + nearest[i].second;
  throw InputError("no joint named '" + name + "'; the nearest names: " + names +
                       " (`kinema info` lists them all)",
                   "look_at");
}

ClipView::ClipView(const Skeleton& skeleton, const Motion& motion, const ClipOptions& options)
    : skeleton_(&skeleton),
      motion_(&motion),
      options_(options),
      sides_(body_sides(skeleton)),
      joints_(joint_at_tip(skeleton)),
      linked_(offset_parents(skeleton)) {
  detach_static_roots(skeleton, motion, linked_, joints_);
}

namespace {

// A bone radius or camera distance that leaves nothing to see (a figure under two pixels
// tall, bones thinner than a ten-thousandth of it or wider than it, the eye inside the
// figure) is refused, relative to the figure, rather than rendered as blank frames.
void check_visible(const ClipOptions& options, double figure_height, double bone_radius) {
  options.camera.validate();
  const auto text = [](double value) {
    char out[32];
    std::snprintf(out, sizeof out, "%.4g", value);
    return std::string(out);
  };
  const std::string height = text(figure_height);
  if (!(bone_radius >= 1e-4 * figure_height && bone_radius <= figure_height))
    throw InputError(
        "the bone radius must be between a ten-thousandth of the figure's height "
        "and its height (" +
            height + " length units)",
        "bone_radius");
  if (!options.camera.distance) return;
  const double distance = *options.camera.distance;
  // The figure's image is figure_height * height_px / (2 tan(fov / 2) distance) pixels tall;
  // an orthographic view is fitted, and its distance only places the eye.
  const double tan_half = std::tan(0.5 * options.camera.fov_deg * M_PI / 180.0);
  const double farthest = options.camera.orthographic
                              ? 1e4 * figure_height
                              : figure_height * options.height / (2.0 * tan_half * 2.0);
  if (!(distance >= bone_radius && distance <= farthest))
    throw InputError("the camera distance must be between the bone radius (" + text(bone_radius) +
                         ") and " + text(farthest) +
                         " length units, where the figure is still two pixels tall",
                     "distance");
}

// What a sample of the frames says of the figure's size (see height_of_figure).
struct MotionScale {
  double size = 0.0;            // the median over the frames of the largest side of the box
  std::vector<double> lengths;  // each bone's median length, from its parent's tip to its tip
};

// Some 256 frames spread over the clip: a median needs no more, and a long clip no pass of
// its own.
MotionScale motion_scale(const Skeleton& skeleton, int n, const PoseAt& pose_at) {
  const int samples = std::min(n, 256);
  const std::size_t bones = skeleton.bones.size();
  std::vector<double> sizes;
  std::vector<std::vector<double>> lengths(bones);
  for (int k = 0; k < samples; ++k) {
    const int f = samples < 2 ? 0 : int(std::lround(double(k) * (n - 1) / (samples - 1)));
    const Pose& pose = pose_at(f);
    Bounds box;
    for (const auto& p : pose.tip) box.extend(p);
    for (const auto& p : pose.start) box.extend(p);
    sizes.push_back((box.max - box.min).maxCoeff());
    for (std::size_t i = 0; i < bones; ++i) {
      const int parent = skeleton.bones[i].parent;
      lengths[i].push_back(parent < 0 ? 0.0 : (pose.tip[i] - pose.tip[std::size_t(parent)]).norm());
    }
  }
  MotionScale scale;
  scale.size = median(sizes);
  for (auto& l : lengths) scale.lengths.push_back(median(std::move(l)));
  return scale;
}

// The figure's height, which sizes the bones, the floor and the camera's limits: the size the
// figure has over the frames, the median of the largest side of each frame's box, which a
// lying or crawling figure keeps and a stray frame does not change. Not the rest pose's: a
// clip of joint positions has none, and it must draw as the clip it was taken from; and some
// files' rest poses are degenerate or small beside what their translation channels place
// (Rokoko's dance, 154 tall, has a rest pose that gave bones of radius 0.44).
double height_of_figure(const Skeleton& skeleton, const Eigen::Vector3d& up,
                        const MotionScale& scale) {
  if (scale.size > 1e-9) return scale.size;
  const double height = rest_height(skeleton, up);
  return height > 1e-9 ? height : 1.0;
}

PoseAt forward_kinematics_of(const Skeleton& skeleton, const Motion& motion, Pose& scratch) {
  return [&](int f) -> const Pose& {
    forward_kinematics(skeleton, motion.frame(f), scratch);
    return scratch;
  };
}

}  // namespace

Axis up_axis(const Skeleton& skeleton, const Motion& motion, const ClipOptions& options) {
  return options.up ? *options.up : detect_up_axis(skeleton, motion);
}

double figure_height(const Skeleton& skeleton, const Motion& motion, const Eigen::Vector3d& up) {
  Pose scratch;
  return height_of_figure(skeleton, up,
                          motion_scale(skeleton, motion.frame_count(),
                                       forward_kinematics_of(skeleton, motion, scratch)));
}

ClipView ClipView::analyse(const Skeleton& skeleton, const Motion& motion,
                           const ClipOptions& options) {
  return analyse(skeleton, motion, options, render::trail_joints(skeleton, options.trail));
}

ClipView ClipView::analyse(const Skeleton& skeleton, const Motion& motion,
                           const ClipOptions& options, std::vector<TrailJoint> trail) {
  if (!trail.empty() && !(options.trail_seconds > 0))
    throw InputError("a trail lasts more than 0 seconds", "trail_seconds");
  ClipView view(skeleton, motion, options);
  view.trail_joints_ = std::move(trail);
  view.trail_window_ = int(std::floor(options.trail_seconds * motion.frames_per_second + 1e-9));
  Pose scratch;
  const PoseAt pose_at = forward_kinematics_of(skeleton, motion, scratch);
  view.up_ = Eigen::Vector3d::Unit(int(up_axis(skeleton, motion, options)));
  // Before the passes over the motion: a name that is not there fails at once.
  if (!options.camera.look_at.empty())
    view.camera_subject_.look_at = find_joint(skeleton, options.camera.look_at);
  view.measure_figure(pose_at);
  Bounds all;
  std::vector<double> lowest = view.scan_motion(pose_at, all);
  view.check_in_range(all);
  view.place_ground(std::move(lowest), all);
  view.plan_camera(pose_at);
  return view;
}

void ClipView::measure_figure(const PoseAt& pose_at) {
  const MotionScale scale = motion_scale(*skeleton_, frame_count(), pose_at);
  figure_height_ = height_of_figure(*skeleton_, up_, scale);
  bone_radius_ = options_.figure.bone_radius > 0 ? options_.figure.bone_radius
                                                 : default_bone_radius(figure_height_);
  bone_radii_ = render::bone_radii(*skeleton_, scale.lengths, bone_radius_);
  check_visible(options_, figure_height_, bone_radius_);
}

// One pass over the motion: the box around every pose into `all`, the trails' tips, and
// each frame's lowest surface of any body (returned).
std::vector<double> ClipView::scan_motion(const PoseAt& pose_at, Bounds& all) {
  const int n = frame_count();
  std::vector<double> lowest(static_cast<std::size_t>(n), 1e300);
  const Eigen::Vector3f up_f = up_.cast<float>();
  for (int f = 0; f < n; ++f) {
    const Pose& pose = pose_at(f);
    for (const auto& p : pose.tip) all.extend(p);
    for (const auto& p : pose.start) all.extend(p);
    for (const TrailJoint& joint : trail_joints_)
      trail_tips_.push_back(pose.tip[std::size_t(joint.bone)].cast<float>());
    double& low = lowest[std::size_t(f)];
    for (const Capsule& c : figure(pose, options_.figure).capsules) {
      low =
          std::min({low, double(up_f.dot(c.start)) - c.radius, double(up_f.dot(c.end)) - c.radius});
    }
  }
  return lowest;
}

// The renderer draws in single precision: a figure far from the origin compared with its
// own size loses its shape, or vanishes (a figure 1e12 units out rendered blank frames
// with exit 0). At 10^4 heights out, float's step is 6e-4 of the height, under a pixel at
// 720 rows. Refused rather than drawn wrong.
void ClipView::check_in_range(const Bounds& all) const {
  const double farthest = std::max(all.max.cwiseAbs().maxCoeff(), all.min.cwiseAbs().maxCoeff());
  if (frame_count() == 0 || !(farthest > max_distance_in_heights * figure_height_)) return;
  char message[200];
  std::snprintf(message, sizeof message,
                "the figure (%.3g high) reaches %.3g length units from the origin, more than "
                "%.0f times its height: too far to draw in single precision",
                figure_height_, farthest, max_distance_in_heights);
  throw InputError(message);
}

// The floor: under the lowest surface of any body, so that the feet touch it. Some
// captures drift (CMU 07_05's floor rises by 15% of the body height over the clip), so
// the follow camera, which sees a second or two at a time, keeps the floor under the
// nearby footfalls: the lowest point within 0.6 s either side (a foot is planted in
// every half gait cycle), smoothed. The fixed camera uses the lowest point of all.
void ClipView::place_ground(std::vector<double> lowest, const Bounds& all) {
  const int n = frame_count();
  const double global_lowest = n ? *std::min_element(lowest.begin(), lowest.end()) : 0.0;
  const double frames_per_second = motion_->frames_per_second;
  ground_heights_.assign(static_cast<std::size_t>(n), global_lowest);
  if (options_.camera.mode == CameraMode::follow && n > 0) {
    // Clamped before conversion: a window wider than the clip is the whole clip.
    const double reach = std::clamp(std::round(0.6 * frames_per_second), 1.0, double(n));
    const std::vector<double> envelope = sliding_minimum(lowest, int(reach));
    ground_heights_ = gaussian_smooth(std::span<const double>(envelope), 0.25 * frames_per_second,
                                      SmoothEnds::renormalise);
  }
  const Eigen::Vector3d centre = 0.5 * (all.min + all.max);
  fixed_ground_centre_ = centre - up_ * up_.dot(centre) + up_ * global_lowest;
  const Eigen::Vector3d half = 0.5 * (all.max - all.min);
  const double half_diagonal = (half - up_ * up_.dot(half)).norm();
  fixed_fade_radius_ = std::max(3.0 * figure_height_, half_diagonal + 1.5 * figure_height_);
}

// What the camera follows (the sides' joints, the bones placed by translations of their
// own) and its path over the motion.
void ClipView::plan_camera(const PoseAt& pose_at) {
  const SideJoints sides = facing_joints(*skeleton_, sides_);
  camera_subject_.left = sides.left;
  camera_subject_.right = sides.right;
  for (std::size_t i = 0; i < skeleton_->bones.size(); ++i) {
    const Bone& bone = skeleton_->bones[i];
    const auto& t = bone.channels.translation;
    if (bone.parent >= 0 && std::any_of(t.begin(), t.end(), [](int c) { return c >= 0; }))
      camera_subject_.placed.push_back(int(i));
  }
  camera_path_ = camera_path(frame_count(), pose_at, up_, ground_heights_, figure_height_,
                             motion_->frames_per_second, double(options_.width) / options_.height,
                             bone_radius_ * options_.figure.joint_radius_scale, options_.camera,
                             camera_subject_);
}

Pose ClipView::pose(int frame_index) const {
  Pose pose;
  forward_kinematics(*skeleton_, motion_->frame(frame_index), pose);
  return pose;
}

std::size_t ClipView::summary_bytes() const {
  return ground_heights_.capacity() * sizeof(double) +
         camera_path_.targets.capacity() * sizeof(Eigen::Vector3d) +
         trail_tips_.capacity() * sizeof(Eigen::Vector3f);
}

std::vector<int> ClipView::trail_frames(int frame_index) const {
  return trail_frame_indices(frame_index, trail_window_,
                             trail_frame_step(motion_->frames_per_second));
}

Figure ClipView::trails(int frame_index, const FigureStyle& style, int first, int count) const {
  Figure out;
  out.opacity = style.opacity;
  out.casts_shadow = false;
  if (count <= 0) return out;
  const std::vector<int> frames = trail_frames(frame_index);
  const std::size_t joints = trail_joints_.size();
  const double ground = ground_height(frame_index);
  std::vector<float> ages;
  for (int g : frames) ages.push_back(float(frame_index - g) / float(std::max(trail_window_, 1)));
  std::vector<Eigen::Vector3f> points(frames.size());
  // Thinner than a bone, so that the line never hides the limb it leaves.
  const float radius = float(0.45 * bone_radius_);
  for (int j = first; j < first + count; ++j) {
    const TrailJoint& joint = trail_joints_[std::size_t(j)];
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const Eigen::Vector3f& tip = trail_tips_[std::size_t(frames[k]) * joints + std::size_t(j)];
      points[k] = trail_point(tip.cast<double>(), joint, up_, ground).cast<float>();
    }
    const BodySide side = joint.on_ground ? BodySide::centre : sides_[std::size_t(joint.bone)];
    const Color& color = side == BodySide::left    ? style.left
                         : side == BodySide::right ? style.right
                                                   : style.centre;
    append_fading_trail(points, ages, color, options_.background, radius, out);
  }
  return out;
}

Figure ClipView::figure(const Pose& pose, const FigureStyle& style) const {
  return make_figure(pose.start, pose.tip, sides_, joints_, linked_, style, bone_radii_);
}

Figure ClipView::figure(const Pose& pose, const FigureStyle& style, int first_bone,
                        int bone_count) const {
  const std::size_t first = std::size_t(first_bone), count = std::size_t(bone_count);
  const std::vector<bool> joints(joints_.begin() + std::ptrdiff_t(first),
                                 joints_.begin() + std::ptrdiff_t(first + count));
  // A bone's parents are its motion's: their indices counted from the motion's first bone.
  std::vector<int> linked(linked_.begin() + std::ptrdiff_t(first),
                          linked_.begin() + std::ptrdiff_t(first + count));
  for (int& parent : linked)
    if (parent >= 0) parent -= first_bone;
  return make_figure(std::span(pose.start).subspan(first, count),
                     std::span(pose.tip).subspan(first, count),
                     std::span(sides_).subspan(first, count), joints, linked, style,
                     std::span(bone_radii_).subspan(first, count));
}

Figure ClipView::figure(int frame_index, const FigureStyle& style) const {
  return figure(pose(frame_index), style);
}

Scene ClipView::scene(int frame_index) const {
  Scene scene = stage(frame_index);
  scene.figures.push_back(figure(frame_index, options_.figure));
  if (!trail_joints_.empty())
    scene.figures.push_back(trails(frame_index, options_.figure, 0, int(trail_joints_.size())));
  return scene;
}

Scene ClipView::stage(int frame_index) const {
  Scene scene;
  scene.width = options_.width;
  scene.height = options_.height;
  scene.background = options_.background;
  scene.transparent = options_.transparent;
  scene.camera = camera(frame_index);
  // Seen from below, the floor would lie over the figure and its shadow darken it: left out.
  const bool from_below = up_.dot(scene.camera.eye) < ground_height(frame_index);
  if (options_.ground && !from_below) {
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
  return scene;
}

std::string ClipView::label(int frame_index) const {
  char text[64];
  const double seconds = frame_index / motion_->frames_per_second;
  // Resampled (a video): the source's frame shown nearest this instant. fps_warp keeps the
  // first frame's number and the duration, so the instant is the same in both.
  const double source_rate = options_.label_frames_per_second;
  const int number = source_rate > 0
                         ? motion_->first_frame + int(std::lround(seconds * source_rate))
                         : frame_number(frame_index);
  std::snprintf(text, sizeof text, "frame %d   %.3f s", number, seconds);
  return text;
}

Image render_frame(Renderer& renderer, const ClipView& clip, int frame_index) {
  Image image;
  finish_frame(clip, frame_index, renderer.render(clip.scene(frame_index)), image);
  return image;
}

void finish_frame(const ClipView& clip, int frame_index, const Pixels& pixels, Image& out) {
  to_image(pixels, clip.options().transparent ? 4 : 3, out);
  if (clip.options().label) {
    draw_label(out, clip.label(frame_index), luminance(clip.options().background));
  }
}

}  // namespace kinema::render
