// Motions given as joint positions: a (frames × joints × 3) array of world positions and a
// parent for each joint, as motion models output them (HumanML3D's new_joints/*.npy), made
// into a Clip like any other.
//
// Each joint becomes a bone of length 0 with a zero OFFSET and the channels tx ty tz: the
// root's its world position, every other joint's its position minus its parent's. There are
// no rotations, so forward kinematics gives the positions back (kinematics.h: start_i =
// tip_p + t_i), a warp lerps them (timewarp.h interpolates translations linearly), `kinema
// positions` writes them back, and the renderer draws a capsule from each joint to its
// parent (figure.h) like any other skeleton. Left and right are read from the joint names.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/mocap/clip.h"

namespace kinema {

// A named chain of joints: the joints in array order, each one's parent (-1 for a root,
// always before its children).
struct Chain {
  std::string name;    // what --chain takes: "t2m"
  std::string source;  // where the joints, their order and their parents are written down
  std::vector<std::string> joints;
  std::vector<int> parents;
};

// The presets: "t2m" (HumanML3D's 22 joints), "smpl" (24), "h36m" (17).
std::span<const Chain> chains();
// The preset named `name`, or nullptr when there is none.
const Chain* find_chain(std::string_view name);
// The presets' names, "t2m, smpl, h36m", for messages.
std::string chain_names();

// A Clip (ClipFormat::positions) from frame_count × joints × 3 world positions, row-major
// (joint j of frame f at xyz[3 * (f * joints + j)]), joints = parents.size(). Its frames are
// numbered from 0. `names`: one per joint, or empty for joint_0, joint_1, ...
// InputError "source: ..." with subject "positions" (a value not finite, or the array's size
// not frame_count × joints × 3), "parents" (none, too many, a parent not before its child),
// "names" (a count that is not the joints', a name empty or given twice) or
// "frames_per_second" (outside Motion's bounds).
Clip clip_from_positions(std::span<const double> xyz, int frame_count, std::vector<int> parents,
                         std::vector<std::string> names, double frames_per_second,
                         const std::string& source = "<positions>");

}  // namespace kinema
