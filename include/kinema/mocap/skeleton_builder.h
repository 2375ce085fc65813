// From a skeleton as a file states it to the flat runtime Skeleton (as ozz's RawSkeleton →
// SkeletonBuilder). A reader (ASF, BVH) turns text into a SkeletonDocument, one small
// function per section; build_skeleton() then does what every format needs once: angle
// units, the depth-first parent-before-child order, channel offsets, the classification of
// each bone's channels, and the checks on the structure (duplicate names, parents, cycles).
// Tests build documents in code.
#pragma once

#include <string>
#include <vector>

#include "kinema/mocap/skeleton.h"

namespace kinema {

struct DocumentBone {
  // Everything but `parent`, `channel_offset`, `channels`, `axis` and `axis_inverse`,
  // which build_skeleton() works out. Angles (axis_angles_rad, rotation limits) are in the
  // document's angle unit until then, whatever the names say.
  Bone bone;
  int line = 0;       // where the bone is defined, for messages (0: nowhere)
  bool root = false;  // a top of the hierarchy (ASF's root, each BVH ROOT): it has no parent
};

// "`parent` has child `child`", indices into SkeletonDocument::bones. A bone's children are
// laid out in the order of their links.
struct DocumentLink {
  int parent = 0;
  int child = 0;
  int line = 0;  // where the file says so
};

struct SkeletonDocument {
  std::string path;  // for messages
  std::string version;
  std::string name;
  std::string documentation;
  double mass_unit = 1.0;
  double length_unit = 1.0;
  bool angles_in_degrees = true;  // the unit of the angles in `bones` (and of the motion's)
  Eigen::Vector3d root_orientation = Eigen::Vector3d::Zero();  // ASF's, in the angle unit
  std::vector<DocumentBone> bones;                             // in file order
  std::vector<DocumentLink> links;                             // in file order
};

// At most this many bones in a skeleton, so that memory stays bounded however the input is
// made (the readers stop at it while reading; the builder checks documents made in code).
inline constexpr int max_skeleton_bones = 10000;

// The Skeleton: the roots in document order, each followed depth first by its descendants
// (children in link order), so that every parent comes before its children. InputError
// "path:line: ..." for a duplicate bone name, a bone with two parents, a bone that is not a
// root and has no parent or is not reachable from a root (a cycle), a channel given twice,
// or more than max_skeleton_bones bones.
Skeleton build_skeleton(SkeletonDocument document);

// The per-bone facts forward kinematics and sampling read every frame (Bone::channels),
// from the bone's dofs and rotation convention. build_skeleton() calls it; a test that
// changes a built bone's dofs calls it again.
BoneChannels classify_channels(const Bone& bone);

}  // namespace kinema
