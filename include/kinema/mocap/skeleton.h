// Skeleton: the bones of an Acclaim ASF or a BVH file as a flat array in parent-before-child
// order, built by build_skeleton() (skeleton_builder.h).
//
// Bone 0 is always a root. Every other bone's parent index is smaller than its own, so
// forward kinematics is one forward loop (see kinematics.h). There are no child pointers.
// An ASF skeleton has one root; a BVH file may have several ROOTs, each a bone with parent
// -1 followed by its descendants (forward kinematics needs nothing above them, and a
// synthetic bone above them would be drawn and written out as a joint the file never had).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "kinema/mocap/rotation.h"

namespace kinema {

// One channel of motion data: a rotation about, or translation along, an axis, or a
// change of bone length (`l`).
enum class Dof : std::uint8_t { rx, ry, rz, tx, ty, tz, l };

const char* dof_name(Dof dof);  // "rx", …, "l"
bool is_rotation(Dof dof);
bool is_translation(Dof dof);
Axis dof_axis(Dof dof);  // the axis of a rotation or translation DOF

struct DofLimit {
  double min = -1e300;  // radians for rotations, length units otherwise
  double max = 1e300;
};

// Which of a bone's channels do what, classified once when the skeleton is built, since
// forward kinematics and sampling need it every frame. Numbers count from the bone's first
// channel.
struct BoneChannels {
  // The rotation channels in the order they are applied, rotation.h's Acclaim convention
  // (R = R_{axes[n-1]} ··· R_{axes[0]}): an ASF bone's in its DOF order, a BVH joint's in the
  // reverse of its channel list.
  std::array<int, 3> rotation{};
  std::array<Axis, 3> rotation_axes{Axis::x, Axis::y, Axis::z};
  int rotation_count = 0;
  std::array<int, 3> translation{-1, -1, -1};  // along x, y, z; -1: none
  int length = -1;                             // the `l` channel; -1: none

  std::span<const int> rotations() const { return {rotation.data(), std::size_t(rotation_count)}; }
  std::span<const Axis> axes() const { return {rotation_axes.data(), std::size_t(rotation_count)}; }
};

struct Bone {
  std::string name;
  int parent = -1;  // index into Skeleton::bones; -1 for a root
  int id = 0;       // the ASF `id` (0 for the root)

  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // unit, in world axes at rest
  double length = 0.0;                                  // length units

  // Where the bone starts relative to its parent's tip, in the parent's frame (kinematics.h).
  // A BVH joint's OFFSET; zero for Acclaim bones except the root, whose offset is the
  // ASF's `position` (a root's offset is its place in the world).
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();

  // The `axis a b c ORDER` line: the bone's local frame relative to the world at rest.
  Eigen::Vector3d axis_angles_rad = Eigen::Vector3d::Zero();
  std::array<Axis, 3> axis_order{Axis::x, Axis::y, Axis::z};
  Eigen::Matrix3d axis = Eigen::Matrix3d::Identity();          // C
  Eigen::Matrix3d axis_inverse = Eigen::Matrix3d::Identity();  // C⁻¹ = Cᵀ

  // The DOFs in file order; this is also the order of the bone's channels in a Motion.
  std::vector<Dof> dofs;
  std::vector<DofLimit> limits;  // empty, or one per DOF
  // How the rotation DOFs compose (rotation.h): false for Acclaim's order of application,
  // true for BVH's channel list, each rotation about the axes the ones before it turned.
  bool rotations_about_own_axes = false;
  BoneChannels channels;  // from dofs and rotations_about_own_axes, by build_skeleton()
  // Rotation DOFs that force_all_joints_3dof() (acclaim.h) appended to `dofs` for an AMC
  // written with :FORCE-ALL-JOINTS-BE-3DOF; the bone's rotations then apply x, y, z
  // (R = Rz·Ry·Rx, as mocapPlayer applies them), whatever their order in `dofs`.
  int forced_rotations = 0;

  double body_mass = 0.0;                                    // `bodymass`, 0 when absent
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  // `cofmass`

  int channel_offset = 0;  // first channel of this bone in a Motion frame
};

struct Skeleton {
  std::string path;  // where it was read from, for messages
  std::string version;
  std::string name;
  std::string documentation;

  // :units. Lengths are kept in the file's own units; `length_unit` is only reported.
  double mass_unit = 1.0;
  double length_unit = 1.0;
  bool angles_in_degrees = true;

  // An ASF root is bones[0]: its dofs are its `order` (e.g. TX TY TZ RX RY RZ), its
  // axis_order/axis the `axis` line applied to `orientation`, its offset the `position`.
  // Direction and length are 0.
  Eigen::Vector3d root_orientation_rad = Eigen::Vector3d::Zero();

  // Widened by force_all_joints_3dof() (acclaim.h): every bone with DOFs has rx, ry and rz.
  bool all_joints_3dof = false;

  std::vector<Bone> bones;
  int channel_count = 0;  // channels in one Motion frame, summed over all bones

  // Index of the bone named `name`, or -1.
  int find_bone(std::string_view name) const;
};

// The skeleton's joints: the root and every bone tip that another bone starts from, but for
// zero-length dummy bones that never leave their parent's tip (its joint is drawn there).
// (End effectors, like the toes and the head, end in the capsule's rounded cap.)
std::vector<bool> joint_at_tip(const Skeleton& skeleton);

}  // namespace kinema
