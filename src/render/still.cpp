#include "kinema/render/still.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "kinema/base/error.h"
#include "kinema/base/file_kind.h"
#include "kinema/image/image.h"
#include "kinema/render/strip.h"

namespace kinema::render {
namespace {

// A pose of `motion` as a motion of one frame; with `reference`, its roots' horizontal
// translation is the reference frame's, so that a filmstrip's poses do not travel.
Motion pose_motion(const Skeleton& skeleton, const Motion& motion, int frame,
                   std::optional<int> reference, Axis up) {
  Motion pose = motion;
  const std::span<const double> row = motion.frame(frame);
  pose.channels.assign(row.begin(), row.end());
  if (!reference) return pose;
  const std::span<const double> ref = motion.frame(*reference);
  for (const Bone& bone : skeleton.bones) {
    if (bone.parent >= 0) continue;
    for (int a = 0; a < 3; ++a) {
      const int channel = bone.channels.translation[std::size_t(a)];
      if (channel >= 0 && a != int(up))
        pose.channels[std::size_t(bone.channel_offset + channel)] =
            ref[std::size_t(bone.channel_offset + channel)];
    }
  }
  return pose;
}

// The style of pose k of n in row `row`: the row's colours; a strobe's earlier poses lighter.
FigureStyle pose_style(const StillOptions& options, int row, int k, int n) {
  FigureStyle style = scene_style(options.clip.figure, row);
  if (options.style == StillStyle::filmstrip || n < 2) return style;
  const float t = 0.7f * (1.0f - float(k) / float(n - 1));
  const Color& page = options.clip.background;
  style.left = mix(style.left, page, t);
  style.right = mix(style.right, page, t);
  style.centre = mix(style.centre, page, t);
  return style;
}

Eigen::Vector3d flat(const Eigen::Vector3d& v, const Eigen::Vector3d& up) {
  return v - up * up.dot(v);
}

Eigen::Vector3d screen_right(const Camera& camera) {
  const Eigen::Vector3d forward = (camera.target - camera.eye).normalized();
  return forward.cross(camera.screen_up.value_or(camera.up)).normalized();
}

// Along `axis`, the least and most any capsule of `figure` reaches.
std::pair<double, double> reach(const Figure& figure, const Eigen::Vector3d& axis) {
  double lo = 1e300, hi = -1e300;
  const Eigen::Vector3f a = axis.cast<float>();
  for (const Capsule& c : figure.capsules)
    for (const Eigen::Vector3f& p : {c.start, c.end}) {
      lo = std::min(lo, double(a.dot(p) - c.radius));
      hi = std::max(hi, double(a.dot(p) + c.radius));
    }
  return {lo, hi};
}

// One row: a scene of the poses, and what the labels and trail need of it.
struct Row {
  std::vector<Clip> poses;  // each pose's clip (the skeleton shared by copy)
  std::unique_ptr<SceneView> view;
  Scene scene;
  std::vector<int> frames;
  double spacing = 0.0;
  Eigen::Vector3d right = Eigen::Vector3d::UnitX();
};

std::unique_ptr<SceneView> pose_view(const Row& row, const StillOptions& options, int index,
                                     const ClipOptions& clip, double offset) {
  std::vector<SceneMember> members;
  const int n = int(row.poses.size());
  for (int k = 0; k < n; ++k)
    members.push_back({&row.poses[std::size_t(k)].skeleton, &row.poses[std::size_t(k)].motion, "",
                       pose_style(options, index, k, n)});
  SceneOptions scene;
  scene.offset = offset;
  return SceneView::analyse(members, clip, scene);
}

Row make_row(const Clip& clip, const StillOptions& options, int index, int row_height) {
  Row row;
  row.frames = still_frames(clip.motion, options);
  const Axis up = options.clip.up ? *options.clip.up : detect_up_axis(clip.skeleton, clip.motion);
  const bool film = options.style == StillStyle::filmstrip;
  for (int frame : row.frames) {
    Clip& pose = row.poses.emplace_back();
    pose.skeleton = clip.skeleton;
    pose.motion = pose_motion(clip.skeleton, clip.motion, frame,
                              film ? std::optional<int>(row.frames.front()) : std::nullopt, up);
  }
  ClipOptions view = options.clip;
  view.height = row_height;
  view.camera.mode = CameraMode::fixed;
  view.camera.orthographic = true;
  view.label = false;
  view.trail.clear();  // the still's own, trail_figure
  view.up = up;
  row.view = pose_view(row, options, index, view, 0.0);
  row.scene = row.view->scene(0, 0);
  if (!view.camera.azimuth_deg && view.camera.view == CameraView::side) {
    // The side view from the figure's right, so that its travel reads left to right: the
    // view three-quarters from the front of its left side, mirrored through the way it faces.
    const Camera& camera = row.scene.camera;
    const Eigen::Vector3d to_eye = flat(camera.eye - camera.target, camera.up).normalized();
    const Eigen::Vector3d right = flat(screen_right(camera), camera.up).normalized();
    view.camera.azimuth_deg = azimuth_deg_of(-(0.5 * to_eye + 0.866 * right), camera.up);
    row.view = pose_view(row, options, index, view, 0.0);
    row.scene = row.view->scene(0, 0);
  }
  row.right = screen_right(row.scene.camera);
  if (film) {
    // Even spacing: the widest pose across the screen, and a little room between.
    for (const Figure& figure : row.scene.figures) {
      const auto [lo, hi] = reach(figure, row.right);
      row.spacing = std::max(row.spacing, 1.1 * (hi - lo));
    }
    row.view = pose_view(row, options, index, view, row.spacing);
    row.scene = row.view->scene(0, 0);
  }
  return row;
}

std::string seconds_label(double seconds) {
  char s[32];
  std::snprintf(s, sizeof s, "%g s", seconds);
  return s;
}

}  // namespace

const char* to_string(StillStyle style) {
  return style == StillStyle::filmstrip ? "filmstrip" : "strobe";
}

std::optional<StillStyle> still_style_from_name(std::string_view name) {
  for (StillStyle style : {StillStyle::strobe, StillStyle::filmstrip})
    if (name == to_string(style)) return style;
  return std::nullopt;
}

std::pair<int, int> default_still_size(int rows) { return {1200, rows == 1 ? 400 : 300 * rows}; }

int default_pose_count(double seconds) {
  return std::clamp(1 + int(std::lround(seconds / 0.4)), 3, 8);
}

std::vector<int> still_frames(const Motion& motion, const StillOptions& options) {
  const int n = motion.frame_count();
  if (n < 2)
    throw InputError("a still of a whole motion needs two frames or more, and this motion has " +
                         std::to_string(n) +
                         "; for one pose: kinema render MOTION --frames 0 -o pose.png",
                     "poses");
  if (options.every_seconds > 0 &&
      std::floor(motion.duration_seconds() / options.every_seconds + 1e-9) + 1 > max_still_poses)
    throw InputError("a pose every " + seconds_label(options.every_seconds) + " of " +
                         seconds_label(motion.duration_seconds()) + " is more than " +
                         std::to_string(max_still_poses) + " poses",
                     "every");
  std::vector<int> frames;
  if (!options.frames.every_frame()) {
    for (int number :
         resolve_frame_list(options.frames, motion.first_frame, motion.frame_number(n - 1)))
      frames.push_back(number - motion.first_frame);
  } else if (options.every_seconds > 0) {
    for (int k = 0; k * options.every_seconds <= motion.duration_seconds() + 1e-9; ++k)
      frames.push_back(frame_index_at(motion, k * options.every_seconds));
  } else {
    const int poses = std::min(
        n, options.poses > 0 ? options.poses : default_pose_count(motion.duration_seconds()));
    for (int k = 0; k < poses; ++k)
      frames.push_back(int(std::lround(double(k) * (n - 1) / std::max(poses - 1, 1))));
  }
  if (frames.size() > std::size_t(max_still_poses))
    throw InputError("the list names " + std::to_string(frames.size()) + " poses, more than " +
                         std::to_string(max_still_poses),
                     "frames");
  return frames;
}

}  // namespace kinema::render

namespace kinema::render {
namespace {

// The pose index at frame f, between the poses' frames (a filmstrip's trail moves with them).
double pose_place(const std::vector<int>& frames, int f) {
  for (std::size_t j = 0; j + 1 < frames.size(); ++j)
    if (f <= frames[j + 1])
      return double(j) + double(f - frames[j]) / std::max(1, frames[j + 1] - frames[j]);
  return double(frames.size() - 1);
}

// The paths of the trail's joints from the first pose to the last, as thin capsules in the
// row's world (a filmstrip's shifted as its poses are).
Figure trail_figure(const Clip& clip, const Row& row, const StillOptions& options, int index) {
  const std::vector<TrailJoint> joints = trail_joints(clip.skeleton, options.clip.trail);
  const Eigen::Vector3d up =
      row.view->options().up
          ? Eigen::Vector3d::Unit(int(*row.view->options().up))
          : Eigen::Vector3d::Unit(int(detect_up_axis(clip.skeleton, clip.motion)));
  std::vector<int> frames = row.frames;
  std::sort(frames.begin(), frames.end());
  const bool film = options.style == StillStyle::filmstrip;
  double ground = 1e300, radius = 1e300;
  for (const Capsule& c : row.scene.figures.back().capsules)
    radius = std::min(radius, double(c.radius));
  for (const Figure& figure : row.scene.figures) ground = std::min(ground, reach(figure, up).first);
  const FigureStyle style = scene_style(options.clip.figure, index);
  Pose pose;
  forward_kinematics(clip.skeleton, clip.motion.frame(row.frames.front()), pose);
  const Eigen::Vector3d root_ref = pose.tip[0];
  const int step = std::max(1, (frames.back() - frames.front()) / 400);
  Figure trail;
  std::vector<Eigen::Vector3d> last(joints.size());
  for (int f = frames.front(); f <= frames.back(); f += step) {
    forward_kinematics(clip.skeleton, clip.motion.frame(f), pose);
    const Eigen::Vector3d shift =
        film ? Eigen::Vector3d(pose_place(row.frames, f) * row.spacing * row.right -
                               flat(pose.tip[0] - root_ref, up))
             : Eigen::Vector3d::Zero();
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const Eigen::Vector3d p =
          trail_point(pose.tip[std::size_t(joints[j].bone)], joints[j], up, ground) + shift;
      if (f > frames.front())
        trail.capsules.push_back(
            {last[j].cast<float>(), p.cast<float>(), float(0.5 * radius),
             joints[j].on_ground ? style.centre : mix(style.left, {0, 0, 0}, 0.2f)});
      last[j] = p;
    }
  }
  return trail;
}

std::string seconds_text(double seconds) {
  char s[32];
  std::snprintf(s, sizeof s, "%.2f s", seconds);
  return s;
}

// Under each pose its time; the row's name in its top-left corner.
void label_row(Image& image, const Row& row, const std::string& name, double frames_per_second,
               const Color& background) {
  const Camera& camera = row.scene.camera;
  const Eigen::Vector3d screen_up = camera.screen_up.value_or(camera.up);
  const double per_unit = image.height / camera.ortho_height;
  const int size = std::max(9, image.height / 16);
  const Rgb ink = text_ink(background);
  std::vector<int> xs, ys;
  for (std::size_t k = 0; k < row.frames.size(); ++k) {
    const auto [left, right] = reach(row.scene.figures[k], row.right);
    const double bottom = reach(row.scene.figures[k], screen_up).first;
    xs.push_back(int(std::lround(
        image.width / 2.0 + (0.5 * (left + right) - row.right.dot(camera.target)) * per_unit)));
    ys.push_back(
        int(std::lround(image.height / 2.0 - (bottom - screen_up.dot(camera.target)) * per_unit)));
  }
  // Poses closer than their times are wide (a strobe of a slow motion): every few a time.
  int closest = image.width;
  for (std::size_t k = 1; k < xs.size(); ++k)
    closest = std::min(closest, std::abs(xs[k] - xs[k - 1]));
  const int wide = text_width("0.00 s", size) + size;
  const std::size_t stride = std::size_t(std::max(1, (wide + closest - 1) / std::max(closest, 1)));
  for (std::size_t k = 0; k < xs.size(); k += stride)
    draw_text(image, xs[k], std::min(ys[k] + size * 3 / 2, image.height - size / 3),
              seconds_text(row.frames[k] / frames_per_second), size, ink, AlignX::center);
  if (!name.empty())
    draw_text(image, size / 2, size * 3 / 2, fit_text_middle(name, size, image.width - size), size,
              ink);
}

}  // namespace

Image render_still(Renderer& renderer, const std::vector<const Clip*>& clips,
                   const std::vector<std::string>& names, const StillOptions& options) {
  const int rows = int(clips.size());
  const int row_height = options.clip.height / std::max(rows, 1);
  if (row_height < min_panel_height || options.clip.width < min_panel_width)
    throw InputError(std::to_string(rows) + " rows leave each " +
                         std::to_string(options.clip.width) + "x" + std::to_string(row_height) +
                         " pixels, under " + std::to_string(min_panel_width) + "x" +
                         std::to_string(min_panel_height) + ": give a larger --size",
                     "size");
  std::vector<Row> made;
  double ortho = 0.0;
  for (int r = 0; r < rows; ++r) {
    made.push_back(make_row(*clips[std::size_t(r)], options, r, row_height));
    if (!options.clip.trail.empty())
      made.back().scene.figures.push_back(
          trail_figure(*clips[std::size_t(r)], made.back(), options, r));
    ortho = std::max(ortho, made.back().scene.camera.ortho_height);
  }
  const int channels = options.clip.transparent ? 4 : 3;
  Image out(options.clip.width, options.clip.height, channels);
  const Color& page = options.clip.background;
  if (!options.clip.transparent) fill(out, {page.r, page.g, page.b});
  for (int r = 0; r < rows; ++r) {
    Row& row = made[std::size_t(r)];
    row.scene.camera.ortho_height = ortho;  // one scale for every row
    Image picture = to_image(renderer.render(row.scene), channels);
    if (options.clip.label)
      label_row(picture, row, names[std::size_t(r)],
                clips[std::size_t(r)]->motion.frames_per_second, page);
    out.background = picture.background;
    paste(out, 0, r * row_height, picture);
  }
  return out;
}

void StillJob::validate() const {
  if (motions.empty()) throw InputError("no motion to draw", "motions");
  const ClipOptions& clip = still.clip;
  if (clip.width < 1 || clip.height < 1 || clip.width > Renderer::max_size ||
      clip.height > Renderer::max_size)
    throw InputError(
        "the image size must be 1 to " + std::to_string(Renderer::max_size) + " a side", "size");
  if (still.poses == 1 || still.poses < 0)
    throw InputError("a still of a motion shows 2 poses or more", "poses");
  const int choices = (still.poses > 0) + (still.every_seconds > 0) + !still.frames.every_frame();
  if (choices > 1) throw InputError("give one of --poses, --every and --frames", "poses");
  if (still.every_seconds < 0) throw InputError("the interval must be positive", "every");
  if (output_path.empty()) throw InputError("no output file", "output");
  check_writable_format(output_path);
  if (clip.transparent && file_kind_for_path(output_path) == FileKind::jpeg)
    throw InputError(output_path + ": JPEG has no alpha channel; use .png for transparency",
                     "transparent");
}

void StillJob::run(std::unique_ptr<Renderer>& renderer, GlBackend gl,
                   const std::function<void(const std::string&)>& warn) const {
  validate();
  std::vector<Clip> clips;
  for (const SceneInput& input : motions) {
    clips.push_back(input.source ? *input.source
                                 : read_clip(input.skeleton_path, input.motion_path,
                                             job_read_options({}, reading, chain)));
    if (warn)
      for (const std::string& warning : clips.back().warnings) warn(warning);
  }
  SceneJob names_of;
  names_of.motions = motions;
  std::vector<const Clip*> pointers;
  for (const Clip& clip : clips) pointers.push_back(&clip);
  if (!renderer) renderer = std::make_unique<Renderer>(gl);
  const Image image = render_still(*renderer, pointers, names_of.names(), still);
  write_image_atomic(output_path, image);
}

}  // namespace kinema::render
