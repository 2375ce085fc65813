// Skeleton: the bones of an Acclaim ASF file as a flat array in parent-before-child order.
//
// Bone 0 is always the root. Every other bone's parent index is smaller than its own, so
// forward kinematics is one forward loop (see kinematics.h). There are no child pointers.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "kinema/rotation.h"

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

struct Bone {
  std::string name;
  int parent = -1;  // index into Skeleton::bones; -1 only for the root
  int id = 0;       // the ASF `id` (0 for the root)

  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // unit, in world axes at rest
  double length = 0.0;                                  // length units

  // The `axis a b c ORDER` line: the bone's local frame relative to the world at rest.
  Eigen::Vector3d axis_angles_rad = Eigen::Vector3d::Zero();
  std::array<Axis, 3> axis_order{Axis::x, Axis::y, Axis::z};
  Eigen::Matrix3d axis = Eigen::Matrix3d::Identity();          // C
  Eigen::Matrix3d axis_inverse = Eigen::Matrix3d::Identity();  // C⁻¹ = Cᵀ

  // The DOFs in file order; this is also the order of the bone's channels in a Motion.
  std::vector<Dof> dofs;
  std::vector<DofLimit> limits;  // empty, or one per DOF

  double body_mass = 0.0;                           // `bodymass`, 0 when absent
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

  // The root is bones[0]: its dofs are its `order` (e.g. TX TY TZ RX RY RZ), its
  // axis_order/axis the `axis` line applied to `orientation`. Direction and length are 0.
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d root_orientation_rad = Eigen::Vector3d::Zero();

  std::vector<Bone> bones;
  int channel_count = 0;  // channels in one Motion frame, summed over all bones

  // Index of the bone named `name`, or -1.
  int find_bone(std::string_view name) const;
};

// Which side of the body each bone is on, read from the names: a `Left`/`Right` prefix
// (LeftArm), or a single leading `l`/`r` when the mirrored name is also a bone (CMU:
// lfemur/rfemur; `lowerback` has no `rowerback`, so it stays on the centre line).
enum class BodySide : std::uint8_t { centre, left, right };
std::vector<BodySide> body_sides(const Skeleton& skeleton);

}  // namespace kinema
