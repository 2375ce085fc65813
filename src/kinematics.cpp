#include "kinema/kinematics.h"

namespace kinema {

void forward_kinematics(const Skeleton& skeleton, std::span<const double> frame,
                        std::span<Eigen::Matrix3d> rotation, std::span<Eigen::Vector3d> start,
                        std::span<Eigen::Vector3d> tip) {
  for (std::size_t i = 0; i < skeleton.bones.size(); ++i) {
    const Bone& bone = skeleton.bones[i];
    const double* channels = frame.data() + bone.channel_offset;
    // Rotation channels in DOF order, the rest gathered by kind.
    double angles[3];
    Axis axes[3];
    int angle_count = 0;
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    double length = bone.length;
    for (std::size_t d = 0; d < bone.dofs.size(); ++d) {
      const Dof dof = bone.dofs[d];
      if (is_rotation(dof)) {
        angles[angle_count] = channels[d];
        axes[angle_count++] = dof_axis(dof);
      } else if (is_translation(dof)) {
        translation[int(dof_axis(dof))] = channels[d];
      } else {
        length += channels[d];
      }
    }
    const Eigen::Matrix3d motion_rotation = euler_to_matrix(
        std::span<const double>(angles, angle_count), std::span<const Axis>(axes, angle_count));
    if (bone.parent < 0) {
      rotation[i] = bone.axis * motion_rotation;
      start[i] = skeleton.root_position + translation;
      tip[i] = start[i];
      continue;
    }
    const Eigen::Matrix3d parent_frame = rotation[bone.parent] * bone.axis;
    rotation[i] = parent_frame * motion_rotation * bone.axis_inverse;
    start[i] = tip[bone.parent] + parent_frame * translation;
    tip[i] = start[i] + rotation[i] * (bone.direction * length);
  }
}

void forward_kinematics(const Skeleton& skeleton, std::span<const double> frame, Pose& pose) {
  const std::size_t n = skeleton.bones.size();
  pose.rotation.resize(n);
  pose.start.resize(n);
  pose.tip.resize(n);
  forward_kinematics(skeleton, frame, pose.rotation, pose.start, pose.tip);
}

Poses forward_kinematics(const Skeleton& skeleton, const Motion& motion) {
  Poses poses;
  poses.bone_count = int(skeleton.bones.size());
  const std::size_t n = std::size_t(motion.frame_count()) * skeleton.bones.size();
  poses.rotation.resize(n);
  poses.start.resize(n);
  poses.tip.resize(n);
  for (int f = 0; f < motion.frame_count(); ++f) {
    const std::size_t at = std::size_t(f) * skeleton.bones.size();
    const std::size_t count = skeleton.bones.size();
    forward_kinematics(skeleton, motion.frame(f), {poses.rotation.data() + at, count},
                       {poses.start.data() + at, count}, {poses.tip.data() + at, count});
  }
  return poses;
}

Bounds bounds(const Poses& poses) {
  Bounds box;
  for (const Eigen::Vector3d& p : poses.tip) box.extend(p);
  for (const Eigen::Vector3d& p : poses.start) box.extend(p);
  return box;
}

}  // namespace kinema
