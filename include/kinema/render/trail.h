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

// A video's trail goes through the joint's place every so many frames rather than at
// each: some trail_points_per_second, the frame step rounded from the rate (every 4th
// frame at 120 frames/s). The capsules of a thin line a frame apart are mostly their
// overlapping caps, and llvmpipe runs the fragment shader over all of each one's
// rectangle: a point each frame cost the frame rate more than the 10% a trail may
// (bench/RESULTS.md, "Several motions in one picture"), and at 30 points a second a hand's
// line still bends smoothly. A long trail_seconds is capped at max_trail_segments.
inline constexpr double trail_points_per_second = 30.0;
inline constexpr int max_trail_segments = 240;
int trail_frame_step(double frames_per_second);

// The frame indices a trail of `window` frames goes through at frame `frame`, oldest first:
// frame - window (or 0), the multiples of `step` after it (or of a larger step, when the
// window would have more than max_trail_segments), then `frame` itself. At multiples, so
// that the line's points stay put from one frame to the next rather than crawl; its ends
// are the window's, so that it covers exactly the last trail_seconds.
std::vector<int> trail_frame_indices(int frame, int window, int step = 1);

// A fading line through `points` (oldest first), one capsule a segment appended to
// `figure`. `ages` are the points' ages as fractions of the trail's length (0: now, 1: its
// oldest instant): a segment of age 0 is `radius` thick and in `color`, older ones thinner
// and closer to `background`, so that the line reads as time running towards the joint and
// a trail that has just started is as bright as the newest part of a long one.
void append_fading_trail(std::span<const Eigen::Vector3f> points, std::span<const float> ages,
                         const Color& color, const Color& background, float radius, Figure& figure);

}  // namespace kinema::render
