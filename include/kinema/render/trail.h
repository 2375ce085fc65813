// Trails: the path a joint has taken, drawn as thin capsules in the Scene of the figure, so
// that they are drawn in the same pass as it (no second render). What `kinema still --trail`
// (the whole path, still.h) and `kinema render --trail` (a fading line of the last seconds,
// clip_view.h) share has one owner here: which joints the names mean, where a joint's trail
// runs, and the video's fading line.
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "kinema/mocap/kinematics.h"
#include "kinema/mocap/skeleton.h"
#include "kinema/render/scene.h"

namespace kinema::render {

// A joint a trail follows: the tip of `bone`, or with `on_ground` the root's path on the
// ground (bone 0's tip projected onto the floor).
struct TrailJoint {
  int bone = 0;
  bool on_ground = false;
};

// The joints `names` name: "root" is the root's path on the ground, any other name a joint
// as find_joint (clip_view.h) finds it. InputError (subject "trail") naming the joint and the
// nearest names there are.
std::vector<TrailJoint> trail_joints(const Skeleton& skeleton, std::span<const std::string> names);

// Where `joint`'s trail runs when the joint is at `tip`: there, or on the ground, the plane
// at `ground_height` along `up`.
inline Eigen::Vector3d trail_point(const Eigen::Vector3d& tip, const TrailJoint& joint,
                                   const Eigen::Vector3d& up, double ground_height) {
  if (!joint.on_ground) return tip;
  return tip - up * up.dot(tip) + up * ground_height;
}

// The most segments a video's trail draws: the points of a longer window are taken every
// few frames (at frame numbers that are multiples of the step, so that the line does not
// crawl from one frame to the next).
inline constexpr int max_trail_segments = 240;

// The frame indices a trail of `window` frames goes through at frame `frame`, oldest first:
// every frame from frame - window (or 0) to `frame`, or every step-th with `frame` last when
// there are more than max_trail_segments + 1.
std::vector<int> trail_frame_indices(int frame, int window);

// A fading line through `points` (oldest first), one capsule a segment appended to
// `figure`. `ages` are the points' ages as fractions of the trail's length (0: now, 1: its
// oldest instant): a segment of age 0 is `radius` thick and in `color`, older ones thinner
// and closer to `background`, so that the line reads as time running towards the joint and
// a trail that has just started is as bright as the newest part of a long one.
void append_fading_trail(std::span<const Eigen::Vector3f> points, std::span<const float> ages,
                         const Color& color, const Color& background, float radius, Figure& figure);

}  // namespace kinema::render
