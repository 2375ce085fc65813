// A motion clip seen through the renderer: the camera path, the ground and the figure
// style worked out once (ClipView::analyse), then a Scene for any frame. `kinema render`
// and the golden tests both draw through this, and a strip combines the Scenes of one
// view's frames (two figures in one Scene, one of them a ghost).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "kinema/mocap/kinematics.h"
#include "kinema/mocap/motion.h"
#include "kinema/mocap/skeleton.h"
#include "kinema/render/camera.h"
#include "kinema/render/figure.h"
#include "kinema/render/renderer.h"
#include "kinema/render/scene.h"
#include "kinema/render/trail.h"

namespace kinema::render {

struct ClipOptions {
  int width = 640;
  int height = 480;
  CameraOptions camera;
  FigureStyle figure;
  Color background = default_background;
  bool transparent = false;
  bool ground = true;
  bool label = false;      // frame number and time in the lower-left corner
  std::optional<Axis> up;  // default: detect_up_axis() (kinematics.h)
  // The rate of the motion whose frame numbers the label shows, when the clip was resampled
  // from it with fps_warp (a video at --fps-out): the label then shows that motion's frame
  // nearest the instant, not the clip's own index. 0: the clip's own frames.
  double label_frames_per_second = 0.0;
  // Joints whose path is drawn (trail.h): names as find_joint takes them, "root" the root's
  // path on the ground. A frame draws each one's last trail_seconds as a fading line in the
  // colour of its side; a still (still.h), its path from the first pose to the last.
  std::vector<std::string> trail;
  double trail_seconds = 1.0;
};

// The axis a clip is drawn with up: options.up, or detect_up_axis (kinematics.h).
Axis up_axis(const Skeleton& skeleton, const Motion& motion, const ClipOptions& options);
// The figure's height, which sizes the bones, the floor and the camera's limits: the median
// over the frames of the largest side of each frame's box (the rest pose's height along `up`
// for a motion that never leaves a point). One definition for every kind of clip, so that
// joint positions taken from a clip draw as the clip.
double figure_height(const Skeleton& skeleton, const Motion& motion, const Eigen::Vector3d& up);

class ClipView {
 public:
  // The heavy step, done once: forward kinematics of every frame, in a few passes that
  // keep no pose, for the floor under the feet and the camera path. What is kept is a
  // small summary per frame (the floor's height, the camera's target, the trails' joints);
  // a frame's pose is worked out again when it is drawn. InputError (subject "trail") for a
  // trail's joint the skeleton does not have, before any pass. The view refers to `skeleton` and
  // `motion`, which must outlive it.
  static ClipView analyse(const Skeleton& skeleton, const Motion& motion,
                          const ClipOptions& options);
  // The same with the trails' joints given rather than options.trail's names: a scene's
  // motions merged into one clip (scene_view.h), each naming joints of its own skeleton.
  static ClipView analyse(const Skeleton& skeleton, const Motion& motion,
                          const ClipOptions& options, std::vector<TrailJoint> trail);
  static ClipView analyse(const Skeleton&, Motion&&, const ClipOptions&) = delete;
  static ClipView analyse(Skeleton&&, const Motion&, const ClipOptions&) = delete;

  int frame_count() const { return motion_->frame_count(); }
  int frame_number(int frame_index) const { return motion_->frame_number(frame_index); }
  const ClipOptions& options() const { return options_; }
  // Forward kinematics of one frame.
  Pose pose(int frame_index) const;
  const Eigen::Vector3d& up() const { return up_; }
  // The radius of the body's bones; a hand's or a face's are thinner (figure.h's bone_radii).
  double bone_radius() const { return bone_radius_; }
  const std::vector<double>& bone_radii() const { return bone_radii_; }
  const CameraSubject& camera_subject() const { return camera_subject_; }
  // The floor's height along up() at a frame (constant for the fixed camera).
  double ground_height(int frame_index) const { return ground_heights_[std::size_t(frame_index)]; }
  double figure_height() const { return figure_height_; }
  Camera camera(int frame_index) const { return camera_path_.camera(frame_index); }
  // The memory the view keeps for its frames, in bytes: the per-frame summary.
  std::size_t summary_bytes() const;

  // The figure at `frame_index` drawn with `style` (its bone radius is ignored: the
  // clip's is used, so that a ghost and a solid figure match).
  Figure figure(int frame_index, const FigureStyle& style) const;
  // The bones first_bone to first_bone + bone_count - 1 of `pose` only: one motion of a
  // scene whose motions are merged into one clip (scene_view.h), each drawn in its style.
  Figure figure(const Pose& pose, const FigureStyle& style, int first_bone, int bone_count) const;
  // The joints whose trails the view follows, and the frames of the motion a trail at
  // `frame_index` runs through, oldest first (the last trail_seconds, some 30 a second:
  // trail_frame_indices, trail_frame_step).
  const std::vector<TrailJoint>& trail_joints() const { return trail_joints_; }
  std::vector<int> trail_frames(int frame_index) const;
  // The trails of trail_joints() first to first + count - 1 at `frame_index`, a segment
  // between each two of trail_frames(): the tips of forward kinematics there (on the floor
  // of `frame_index` for the root's), in `style`'s colour of each joint's side, fading
  // towards the background (append_fading_trail). They cast no shadow.
  Figure trails(int frame_index, const FigureStyle& style, int first, int count) const;
  // Everything for one picture: background, camera, ground, the clip's figure and trails.
  Scene scene(int frame_index) const;
  // The same without the figure: what a scene of several motions draws them in.
  Scene stage(int frame_index) const;
  // "frame 123   1.017 s": the AMC frame number (see label_frames_per_second) and the time
  // since the clip's start.
  std::string label(int frame_index) const;

 private:
  ClipView(const Skeleton& skeleton, const Motion& motion, const ClipOptions& options);
  Figure figure(const Pose& pose, const FigureStyle& style) const;
  // analyse()'s steps, in order (clip_view.cpp).
  void measure_figure(const PoseAt& pose_at);
  std::vector<double> scan_motion(const PoseAt& pose_at, Bounds& all);
  void check_in_range(const Bounds& all) const;
  void place_ground(std::vector<double> lowest, const Bounds& all);
  void plan_camera(const PoseAt& pose_at);

  const Skeleton* skeleton_;
  const Motion* motion_;
  ClipOptions options_;
  std::vector<BodySide> sides_;
  std::vector<bool> joints_;
  std::vector<int> linked_;
  Eigen::Vector3d up_{0, 1, 0};
  double figure_height_ = 1.0;
  double bone_radius_ = 0.02;
  std::vector<double> bone_radii_;
  CameraSubject camera_subject_;
  std::vector<double> ground_heights_;
  Eigen::Vector3d fixed_ground_centre_ = Eigen::Vector3d::Zero();
  double fixed_fade_radius_ = 1.0;
  CameraPath camera_path_;
  std::vector<TrailJoint> trail_joints_;
  int trail_window_ = 0;                     // frames in trail_seconds
  std::vector<Eigen::Vector3f> trail_tips_;  // each frame's tips of trail_joints_
};

// The index of the joint named `name` (CameraOptions::look_at), in any case when only one
// joint has that name so; else InputError (subject "look_at") naming the nearest names.
int find_joint(const Skeleton& skeleton, const std::string& name);

// Renders one frame of `clip` and burns in the label when the options ask for it. RGB,
// or RGBA when the options ask for transparency; 8 bits per channel.
Image render_frame(Renderer& renderer, const ClipView& clip, int frame_index);
// The second half of render_frame, which needs no OpenGL and so runs on any thread: the
// image of frame `frame_index` from the pixels the renderer drew for it, into `out`
// (its memory reused, see to_image).
void finish_frame(const ClipView& clip, int frame_index, const Pixels& pixels, Image& out);

}  // namespace kinema::render
