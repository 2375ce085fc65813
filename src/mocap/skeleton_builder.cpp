#include "kinema/mocap/skeleton_builder.h"

#include <algorithm>
#include <numbers>
#include <unordered_map>

#include "kinema/base/error.h"
#include "kinema/base/text.h"

namespace kinema {
namespace {

constexpr double deg_to_rad = std::numbers::pi / 180.0;

void check_names(const SkeletonDocument& document) {
  std::unordered_map<std::string_view, int> seen;
  for (const DocumentBone& b : document.bones)
    if (!seen.emplace(b.bone.name, 0).second)
      fail_at(document.path, b.line, "duplicate bone name " + quote(b.bone.name));
}

// The angles of the document to radians.
void scale_angles(SkeletonDocument& document, Skeleton& skeleton) {
  const double angle_scale = document.angles_in_degrees ? deg_to_rad : 1.0;
  skeleton.angles_in_degrees = document.angles_in_degrees;
  skeleton.root_orientation_rad = document.root_orientation * angle_scale;
  for (DocumentBone& b : document.bones) {
    b.bone.axis_angles_rad *= angle_scale;
    for (std::size_t d = 0; d < b.bone.limits.size() && d < b.bone.dofs.size(); ++d)
      if (is_rotation(b.bone.dofs[d])) {
        b.bone.limits[d].min *= angle_scale;
        b.bone.limits[d].max *= angle_scale;
      }
  }
}

// Parents from the links, then the roots in order, each followed depth first by its
// descendants (children in link order).
void lay_out(SkeletonDocument& document, Skeleton& skeleton) {
  const std::string& path = document.path;
  std::vector<DocumentBone>& raw = document.bones;
  std::vector<int> parent_line(raw.size(), 0);  // 0: no parent yet
  std::vector<std::vector<int>> children(raw.size());
  for (const DocumentLink& link : document.links) {
    if (link.parent < 0 || link.child < 0 || std::size_t(link.parent) >= raw.size() ||
        std::size_t(link.child) >= raw.size())
      fail_at(path, link.line, "a link names a bone that does not exist");
    const DocumentBone& child = raw[std::size_t(link.child)];
    if (child.root) fail_at(path, link.line, quote(child.bone.name) + " cannot be a child");
    if (parent_line[std::size_t(link.child)] != 0)
      fail_at(path, link.line,
              "bone " + quote(child.bone.name) + " already has a parent (line " +
                  std::to_string(parent_line[std::size_t(link.child)]) + ")");
    parent_line[std::size_t(link.child)] = link.line;
    children[std::size_t(link.parent)].push_back(link.child);
  }
  std::vector<int> new_index(raw.size(), -1);
  std::vector<std::pair<int, int>> stack;  // (document index, new parent index)
  for (std::size_t r = 0; r < raw.size(); ++r) {
    if (!raw[r].root) continue;
    stack.push_back({int(r), -1});
    while (!stack.empty()) {
      const auto [d, new_parent] = stack.back();
      stack.pop_back();
      new_index[std::size_t(d)] = int(skeleton.bones.size());
      Bone bone = std::move(raw[std::size_t(d)].bone);
      bone.parent = new_parent;
      skeleton.bones.push_back(std::move(bone));
      const std::vector<int>& c = children[std::size_t(d)];
      for (auto it = c.rbegin(); it != c.rend(); ++it)
        stack.push_back({*it, new_index[std::size_t(d)]});
    }
  }
  for (std::size_t r = 0; r < raw.size(); ++r) {
    if (new_index[r] >= 0) continue;
    if (parent_line[r] == 0)
      fail_at(path, raw[r].line,
              "bone " + quote(raw[r].bone.name) + " has no parent in :hierarchy");
    fail_at(path, parent_line[r],
            "cycle in :hierarchy: bone " + quote(raw[r].bone.name) + " is not reachable from root");
  }
}

}  // namespace

BoneChannels classify_channels(const Bone& bone) {
  BoneChannels c;
  for (std::size_t d = 0; d < bone.dofs.size(); ++d) {
    const Dof dof = bone.dofs[d];
    if (is_rotation(dof)) {
      if (c.rotation_count == 3) break;  // build_skeleton refuses a DOF given twice
      c.rotation[std::size_t(c.rotation_count)] = int(d);
      c.rotation_axes[std::size_t(c.rotation_count++)] = dof_axis(dof);
    } else if (is_translation(dof)) {
      c.translation[std::size_t(dof_axis(dof))] = int(d);
    } else {
      c.length = int(d);
    }
  }
  if (bone.forced_rotations > 0) {
    // mocapPlayer turns every bone by Rz·Ry·Rx (displaySkeleton.cpp), so the DOFs it adds
    // do not follow the bone's own in the order of application.
    for (int i = 1; i < c.rotation_count; ++i)
      for (int j = i;
           j > 0 && c.rotation_axes[std::size_t(j)] < c.rotation_axes[std::size_t(j - 1)]; --j) {
        std::swap(c.rotation_axes[std::size_t(j)], c.rotation_axes[std::size_t(j - 1)]);
        std::swap(c.rotation[std::size_t(j)], c.rotation[std::size_t(j - 1)]);
      }
  }
  if (bone.rotations_about_own_axes) {
    // rotation.h: a BVH list A1 A2 A3 is R = R_A1·R_A2·R_A3, the Acclaim order A3 A2 A1.
    std::reverse(c.rotation.begin(), c.rotation.begin() + c.rotation_count);
    std::reverse(c.rotation_axes.begin(), c.rotation_axes.begin() + c.rotation_count);
  }
  return c;
}

Skeleton build_skeleton(SkeletonDocument document) {
  Skeleton skeleton;
  skeleton.path = document.path;
  skeleton.version = std::move(document.version);
  skeleton.name = std::move(document.name);
  skeleton.documentation = std::move(document.documentation);
  skeleton.mass_unit = document.mass_unit;
  skeleton.length_unit = document.length_unit;
  if (document.bones.size() > std::size_t(max_skeleton_bones))
    fail_at(document.path, 0, "more than " + std::to_string(max_skeleton_bones) + " bones");
  check_names(document);
  for (const DocumentBone& b : document.bones)
    for (std::size_t d = 0; d < b.bone.dofs.size(); ++d)
      for (std::size_t e = 0; e < d; ++e)
        if (b.bone.dofs[e] == b.bone.dofs[d])
          fail_at(document.path, b.line,
                  "bone " + quote(b.bone.name) + ": channel " + dof_name(b.bone.dofs[d]) +
                      " given twice");
  scale_angles(document, skeleton);
  lay_out(document, skeleton);

  int channel = 0;
  for (Bone& bone : skeleton.bones) {
    bone.axis =
        euler_to_matrix(std::span<const double>(bone.axis_angles_rad.data(), 3), bone.axis_order);
    bone.axis_inverse = bone.axis.transpose();
    bone.channel_offset = channel;
    bone.channels = classify_channels(bone);
    channel += int(bone.dofs.size());
  }
  skeleton.channel_count = channel;
  return skeleton;
}

}  // namespace kinema
