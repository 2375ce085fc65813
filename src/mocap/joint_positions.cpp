#include "kinema/mocap/joint_positions.h"

#include <array>
#include <cmath>
#include <unordered_set>

#include "kinema/base/error.h"
#include "kinema/base/number_format.h"
#include "kinema/mocap/skeleton_builder.h"

namespace kinema {
namespace {

// SMPL's 24 joints, in the order of its kintree_table; HumanML3D's 22 are the first 22 (the
// body joints of the SMPL-H fits of AMASS, without the two hands).
const std::vector<std::string> smpl_joints = {
    "pelvis",     "left_hip",    "right_hip",    "spine1",      "left_knee",     "right_knee",
    "spine2",     "left_ankle",  "right_ankle",  "spine3",      "left_foot",     "right_foot",
    "neck",       "left_collar", "right_collar", "head",        "left_shoulder", "right_shoulder",
    "left_elbow", "right_elbow", "left_wrist",   "right_wrist", "left_hand",     "right_hand"};
const std::vector<int> smpl_parents = {-1, 0, 0, 0,  1,  2,  3,  4,  5,  6,  7,  8,
                                       9,  9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};

std::vector<Chain> make_chains() {
  std::vector<Chain> out;
  out.push_back({"t2m",
                 "HumanML3D (Guo et al., CVPR 2022), paramUtil.py t2m_kinematic_chain "
                 "[[0,2,5,8,11],[0,1,4,7,10],[0,3,6,9,12,15],[9,14,17,19,21],[9,13,16,18,20]]; "
                 "the joints of new_joints/*.npy, Y up, metres; names SMPL's first 22",
                 {smpl_joints.begin(), smpl_joints.begin() + 22},
                 {smpl_parents.begin(), smpl_parents.begin() + 22}});
  out.push_back({"smpl",
                 "SMPL (Loper et al., SIGGRAPH Asia 2015), the model's kintree_table; names as "
                 "the smplx package's joint_names.py",
                 smpl_joints, smpl_parents});
  // Joint 9 is the one VideoPose3D calls "Neck/Nose" (Human3.6M's joint 14, between the neck
  // and the head); 10 is the head's top.
  out.push_back({"h36m",
                 "Human3.6M (Ionescu et al., TPAMI 2014), the 17 of its 32 joints kept by "
                 "VideoPose3D (Pavllo et al., CVPR 2019), common/h36m_dataset.py h36m_skeleton "
                 "after remove_joints",
                 {"hip", "right_hip", "right_knee", "right_foot", "left_hip", "left_knee",
                  "left_foot", "spine", "thorax", "neck_nose", "head", "left_shoulder",
                  "left_elbow", "left_wrist", "right_shoulder", "right_elbow", "right_wrist"},
                 {-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 9, 8, 11, 12, 8, 14, 15}});
  return out;
}

void check_parents(const std::vector<int>& parents, const std::string& source) {
  if (parents.empty()) fail_at(source, 0, "there are no joints (no parents given)", "parents");
  if (parents.size() > std::size_t(max_skeleton_bones))
    fail_at(
        source, 0,
        std::to_string(parents.size()) + " joints, more than " + std::to_string(max_skeleton_bones),
        "parents");
  for (std::size_t j = 0; j < parents.size(); ++j) {
    if (parents[j] >= -1 && parents[j] < int(j)) continue;
    fail_at(source, 0,
            "joint " + std::to_string(j) + "'s parent is " + std::to_string(parents[j]) +
                ": a parent must come before its child (-1 for a root, and joint 0 is one)",
            "parents");
  }
}

std::vector<std::string> checked_names(std::vector<std::string> names, std::size_t joints,
                                       const std::string& source) {
  if (names.empty()) {
    for (std::size_t j = 0; j < joints; ++j) names.push_back("joint_" + std::to_string(j));
    return names;
  }
  if (names.size() != joints)
    fail_at(source, 0,
            std::to_string(names.size()) + " joint names for " + std::to_string(joints) + " joints",
            "names");
  std::unordered_set<std::string> seen;
  for (const std::string& name : names) {
    if (name.empty()) fail_at(source, 0, "a joint name is empty", "names");
    if (!seen.insert(name).second)
      fail_at(source, 0, "the joint name '" + name + "' is given twice", "names");
  }
  return names;
}

Skeleton positions_skeleton(const std::vector<int>& parents, std::vector<std::string> names,
                            const std::string& source) {
  Skeleton skeleton;
  skeleton.path = source;
  skeleton.bones.resize(parents.size());
  for (std::size_t j = 0; j < parents.size(); ++j) {
    Bone& bone = skeleton.bones[j];
    bone.name = std::move(names[j]);
    bone.parent = parents[j];
    bone.id = int(j);
    bone.dofs = {Dof::tx, Dof::ty, Dof::tz};
    bone.channels = classify_channels(bone);
    bone.channel_offset = 3 * int(j);
  }
  skeleton.channel_count = 3 * int(parents.size());
  return skeleton;
}

}  // namespace

std::span<const Chain> chains() {
  static const std::vector<Chain> presets = make_chains();
  return presets;
}

const Chain* find_chain(std::string_view name) {
  for (const Chain& chain : chains())
    if (chain.name == name) return &chain;
  return nullptr;
}

std::string chain_names() {
  std::string names;
  for (const Chain& chain : chains()) names += (names.empty() ? "" : ", ") + chain.name;
  return names;
}

Clip clip_from_positions(std::span<const double> xyz, int frame_count, std::vector<int> parents,
                         std::vector<std::string> names, double frames_per_second,
                         const std::string& source) {
  check_parents(parents, source);
  const std::size_t joints = parents.size();
  if (frame_count < 0 || xyz.size() / 3 / joints != std::size_t(frame_count) ||
      xyz.size() != std::size_t(frame_count) * joints * 3)
    fail_at(source, 0,
            std::to_string(xyz.size()) + " values, not frames × " + std::to_string(joints) +
                " joints × 3 for " + std::to_string(frame_count) + " frames",
            "positions");
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    if (std::isfinite(xyz[i])) continue;
    const std::size_t point = i / 3;
    fail_at(source, 0,
            "frame " + std::to_string(point / joints) + ", joint " +
                std::to_string(point % joints) + ": the position is not a finite number",
            "positions");
  }
  if (!Motion::valid_frames_per_second(frames_per_second)) {
    std::string message = "frames per second must be from ";
    append_number(message, Motion::min_frames_per_second);
    message += " to ";
    append_number(message, Motion::max_frames_per_second);
    fail_at(source, 0, message, "frames_per_second");
  }
  Clip clip;
  clip.format = ClipFormat::positions;
  clip.skeleton =
      positions_skeleton(parents, checked_names(std::move(names), joints, source), source);
  clip.motion.first_frame = 0;
  clip.motion.frames_per_second = frames_per_second;
  clip.motion.channel_count = clip.skeleton.channel_count;
  clip.motion.channels.resize(xyz.size());
  for (std::size_t f = 0; f < std::size_t(frame_count); ++f) {
    const double* in = xyz.data() + f * joints * 3;
    double* out = clip.motion.channels.data() + f * joints * 3;
    for (std::size_t j = 0; j < joints; ++j) {
      const int p = parents[j];
      for (int a = 0; a < 3; ++a)
        out[3 * j + a] = p < 0 ? in[3 * j + a] : in[3 * j + a] - in[3 * std::size_t(p) + a];
    }
  }
  return clip;
}

}  // namespace kinema
