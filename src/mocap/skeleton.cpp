#include "kinema/mocap/skeleton.h"

#include <array>

namespace kinema {

const char* dof_name(Dof dof) {
  static constexpr const char* names[] = {"rx", "ry", "rz", "tx", "ty", "tz", "l"};
  return names[int(dof)];
}

bool is_rotation(Dof dof) { return dof <= Dof::rz; }
bool is_translation(Dof dof) { return dof >= Dof::tx && dof <= Dof::tz; }
Axis dof_axis(Dof dof) { return Axis(int(dof) % 3); }

int Skeleton::find_bone(std::string_view bone_name) const {
  for (std::size_t i = 0; i < bones.size(); ++i)
    if (bones[i].name == bone_name) return int(i);
  return -1;
}

std::vector<bool> joint_at_tip(const Skeleton& skeleton) {
  std::vector<bool> joints(skeleton.bones.size(), false);
  if (!joints.empty()) joints[0] = true;  // the root: its tip is its position
  for (const Bone& bone : skeleton.bones) {
    if (bone.parent >= 0) joints[std::size_t(bone.parent)] = true;
  }
  // A bone that can never leave its parent's tip (a dummy of zero length: no offset, no
  // translation or length channel) has no joint of its own: its parent's is drawn there.
  for (std::size_t i = 0; i < skeleton.bones.size(); ++i) {
    const Bone& bone = skeleton.bones[i];
    const BoneChannels& c = bone.channels;
    if (bone.parent >= 0 && (bone.length == 0 || bone.direction.isZero()) && bone.offset.isZero() &&
        c.length < 0 && c.translation == std::array<int, 3>{-1, -1, -1})
      joints[i] = false;
  }
  return joints;
}

}  // namespace kinema
