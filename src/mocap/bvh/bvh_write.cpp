// Writing BVH (bvh.h), and turning an Acclaim clip into a BVH-shaped one.
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/number_format.h"
#include "kinema/base/text.h"
#include "kinema/mocap/bvh/bvh.h"
#include "kinema/mocap/kinematics.h"
#include "kinema/mocap/skeleton_builder.h"

namespace kinema {
namespace {

const char* channel_name(Dof dof) {
  static constexpr const char* names[] = {"Xrotation", "Yrotation", "Zrotation",
                                          "Xposition", "Yposition", "Zposition"};
  return names[int(dof)];
}

void check_shape(const Skeleton& skeleton, const Motion& motion) {
  if (motion.channel_count != skeleton.channel_count)
    throw std::invalid_argument(
        "format_bvh: the motion has " + std::to_string(motion.channel_count) +
        " channels per frame but the skeleton " + std::to_string(skeleton.channel_count));
  for (const Bone& bone : skeleton.bones) {
    const bool shaped = bone.length == 0 && bone.axis.isIdentity(0) && bone.channels.length < 0 &&
                        (bone.rotations_about_own_axes || bone.channels.rotation_count <= 1);
    if (!shaped)
      throw std::invalid_argument("format_bvh: bone " + bone.name +
                                  " is not of BVH shape (convert with bvh_from_acclaim)");
  }
}

// Indentation shows the nesting to a reader, who cannot follow it past a few dozen levels;
// beyond this depth lines are indented no further, so that the output stays linear in the
// skeleton (a chain of 9,998 joints indented by depth made a 879 KB file 251 MB).
constexpr int max_indent_depth = 32;

void indent(std::string& out, int depth) {
  out.append(std::size_t(std::min(depth, max_indent_depth)), '\t');
}

void append_offset(std::string& out, const Eigen::Vector3d& offset, int depth) {
  indent(out, depth);
  out += "OFFSET";
  for (int a = 0; a < 3; ++a) {
    out += ' ';
    append_number(out, offset[a]);
  }
  out += '\n';
}

// What of each bone's OFFSET is written into its position channels instead (bvh.h): all of
// it on the axes it has a channel for, unless a position would then be out of range.
std::vector<Eigen::Vector3d> offsets_into_channels(const Skeleton& skeleton, const Motion& motion) {
  std::vector<Eigen::Vector3d> moved(skeleton.bones.size(), Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < skeleton.bones.size(); ++i) {
    const Bone& bone = skeleton.bones[i];
    bool fits = true;
    for (int a = 0; a < 3; ++a) {
      const int column = bone.channels.translation[std::size_t(a)];
      if (column < 0) continue;
      for (int f = 0; fits && f < motion.frame_count(); ++f)
        fits = std::abs(motion.frame(f)[std::size_t(bone.channel_offset + column)] +
                        bone.offset[a]) <= bvh_max_magnitude;
      moved[i][a] = bone.offset[a];
    }
    if (!fits) moved[i].setZero();
  }
  return moved;
}

}  // namespace

void name_end_sites(SkeletonDocument& document, std::span<const DocumentLink> end_sites) {
  std::vector<char> is_end_site(document.bones.size(), 0);
  for (const DocumentLink& site : end_sites) is_end_site[std::size_t(site.child)] = 1;
  std::unordered_set<std::string> taken;
  for (std::size_t i = 0; i < document.bones.size(); ++i)
    if (!is_end_site[i]) taken.insert(document.bones[i].bone.name);
  for (const DocumentLink& site : end_sites) {
    const std::string base = document.bones[std::size_t(site.parent)].bone.name + "_end";
    std::string name = base;
    for (int n = 2; taken.count(name) > 0; ++n) name = base + std::to_string(n);
    taken.insert(name);
    document.bones[std::size_t(site.child)].bone.name = std::move(name);
  }
}

namespace {

// The HIERARCHY section: each bone's OFFSET less what `moved` puts into its channels.
void append_hierarchy(std::string& out, const Skeleton& skeleton,
                      const std::vector<Eigen::Vector3d>& moved) {
  const std::size_t n = skeleton.bones.size();
  std::vector<int> child_count(n, 0);
  for (const Bone& bone : skeleton.bones)
    if (bone.parent >= 0) ++child_count[std::size_t(bone.parent)];
  out += "HIERARCHY\n";
  // Parents come before children, depth first: a bone's braces close when the next bone is
  // not below it.
  std::vector<int> open;  // bone indices whose braces are open
  const auto close_to = [&](int parent) {
    while (!open.empty() && open.back() != parent) {
      open.pop_back();
      indent(out, int(open.size()));
      out += "}\n";
    }
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Bone& bone = skeleton.bones[i];
    close_to(bone.parent);
    const int depth = int(open.size());
    indent(out, depth);
    const bool end_site = bone.parent >= 0 && bone.dofs.empty() && child_count[i] == 0;
    if (end_site) {
      out += "End Site\n";
    } else {
      out += (bone.parent < 0 ? "ROOT " : "JOINT ") + bone.name + "\n";
    }
    indent(out, depth);
    out += "{\n";
    append_offset(out, bone.offset - moved[i], depth + 1);
    if (!end_site) {
      indent(out, depth + 1);
      out += "CHANNELS " + std::to_string(bone.dofs.size());
      for (Dof dof : bone.dofs) out += std::string(" ") + channel_name(dof);
      out += '\n';
    }
    open.push_back(int(i));
  }
  close_to(-1);
}

// The MOTION section: angles in degrees, translations with the `moved` OFFSETs added.
void append_motion(std::string& out, const Skeleton& skeleton, const Motion& motion,
                   const std::vector<Eigen::Vector3d>& moved, Digits digits) {
  out += "MOTION\nFrames: " + std::to_string(motion.frame_count()) + "\nFrame Time: ";
  append_number(out, 1.0 / motion.frames_per_second);
  out += '\n';
  std::vector<char> is_angle(std::size_t(skeleton.channel_count), 0);
  std::vector<double> added(std::size_t(skeleton.channel_count), 0.0);  // the moved OFFSETs
  for (std::size_t i = 0; i < skeleton.bones.size(); ++i) {
    const Bone& bone = skeleton.bones[i];
    for (std::size_t d = 0; d < bone.dofs.size(); ++d) {
      is_angle[std::size_t(bone.channel_offset) + d] = is_rotation(bone.dofs[d]);
      if (is_translation(bone.dofs[d]))
        added[std::size_t(bone.channel_offset) + d] = moved[i][int(dof_axis(bone.dofs[d]))];
    }
  }
  out.reserve(out.size() + std::size_t(motion.frame_count()) * motion.channel_count * 12);
  for (int f = 0; f < motion.frame_count(); ++f) {
    const std::span<const double> row = motion.frame(f);
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) out += ' ';
      if (is_angle[c]) {
        append_degrees(out, row[c], digits);
      } else {
        // As it is where no OFFSET moved: -0 + 0 would be written 0.
        append_number(out, added[c] == 0 ? row[c] : row[c] + added[c], digits);
      }
    }
    out += '\n';
  }
}

}  // namespace

std::string format_bvh(const Skeleton& skeleton, const Motion& motion, Digits digits) {
  check_shape(skeleton, motion);
  const std::vector<Eigen::Vector3d> moved = offsets_into_channels(skeleton, motion);
  std::string out;
  append_hierarchy(out, skeleton, moved);
  append_motion(out, skeleton, motion, moved, digits);
  return out;
}

void write_bvh(const std::string& path, const Skeleton& skeleton, const Motion& motion,
               Digits digits) {
  write_file_atomic(path, format_bvh(skeleton, motion, digits));
}

Clip without_constant_translations(const Clip& clip) {
  const Skeleton& skeleton = clip.skeleton;
  const Motion& motion = clip.motion;
  std::vector<int> child_count(skeleton.bones.size(), 0);
  for (const Bone& bone : skeleton.bones)
    if (bone.parent >= 0) ++child_count[std::size_t(bone.parent)];
  std::vector<char> kept(std::size_t(skeleton.channel_count), 1);
  Clip out = clip;
  for (std::size_t i = 0; i < skeleton.bones.size(); ++i) {
    const Bone& bone = skeleton.bones[i];
    const std::array<int, 3>& columns = bone.channels.translation;
    if (bone.parent < 0 || motion.frame_count() == 0 || columns == std::array<int, 3>{-1, -1, -1})
      continue;
    // The joint's position channels go together, or stay together.
    const double* first = motion.frame(0).data() + bone.channel_offset;
    bool constant = true;
    for (int f = 1; constant && f < motion.frame_count(); ++f)
      for (int a = 0; a < 3; ++a)
        if (columns[std::size_t(a)] >= 0 &&
            motion.frame(f)[std::size_t(bone.channel_offset + columns[std::size_t(a)])] !=
                first[columns[std::size_t(a)]])
          constant = false;
    std::vector<Dof> dofs;
    for (Dof dof : bone.dofs)
      if (!is_translation(dof)) dofs.push_back(dof);
    for (int a = 0; a < 3; ++a)
      if (columns[std::size_t(a)] >= 0 &&
          std::abs(bone.offset[a] + first[columns[std::size_t(a)]]) > bvh_max_magnitude)
        constant = false;  // an OFFSET out of range: left as it is
    if (!constant || (dofs.empty() && child_count[i] == 0)) continue;
    Bone& changed = out.skeleton.bones[i];
    for (int a = 0; a < 3; ++a)
      if (columns[std::size_t(a)] >= 0) changed.offset[a] += first[columns[std::size_t(a)]];
    for (std::size_t d = 0; d < bone.dofs.size(); ++d)
      if (is_translation(bone.dofs[d])) kept[std::size_t(bone.channel_offset) + d] = 0;
    changed.dofs = std::move(dofs);
    changed.limits.clear();  // BVH has none
    changed.channels = classify_channels(changed);
  }
  int next = 0;
  for (Bone& bone : out.skeleton.bones) {
    bone.channel_offset = next;
    next += int(bone.dofs.size());
  }
  out.skeleton.channel_count = next;
  out.motion.channel_count = next;
  out.motion.channels.clear();
  out.motion.channels.reserve(std::size_t(motion.frame_count()) * std::size_t(next));
  for (int f = 0; f < motion.frame_count(); ++f) {
    const std::span<const double> row = motion.frame(f);
    for (std::size_t c = 0; c < row.size(); ++c)
      if (kept[c]) out.motion.channels.push_back(row[c]);
  }
  return out;
}

namespace {

// What each Acclaim bone becomes in BVH: position channels when it translates, rotation
// channels when it turns, and where they start in a BVH frame.
struct BvhChannels {
  bool translates = false, rotates = false;
  int translation = -1, rotation = -1;  // columns in a BVH frame, set by bvh_columns
};

std::vector<BvhChannels> bvh_channels_of(const Skeleton& skeleton) {
  std::vector<BvhChannels> kinds;
  for (const Bone& bone : skeleton.bones) {
    if (bone.channels.length >= 0)
      fail_at(skeleton.path, 0,
              "bone " + quote(bone.name) + " has a length channel (l), which BVH cannot express");
    BvhChannels kind;
    kind.translates = bone.channels.translation != std::array<int, 3>{-1, -1, -1};
    // The root turns by C·M even without rotation DOFs (its orientation); another bone by
    // C·M·C⁻¹, the identity without them.
    kind.rotates =
        bone.channels.rotation_count > 0 || (bone.parent < 0 && !bone.axis.isIdentity(0));
    kinds.push_back(kind);
  }
  return kinds;
}

// The BVH joints: one per Acclaim bone, at the tip of its parent, rotations listed Z Y X
// about the joint's own axes (R = Rz·Ry·Rx, applied x, y, z: rotation.h), and an End Site
// at the tip of each bone without children.
SkeletonDocument bvh_document_of(const Skeleton& skeleton, const std::vector<BvhChannels>& kinds) {
  const std::size_t n = skeleton.bones.size();
  std::vector<int> child_count(n, 0);
  for (const Bone& bone : skeleton.bones)
    if (bone.parent >= 0) ++child_count[std::size_t(bone.parent)];
  SkeletonDocument document;
  document.path = skeleton.path;
  document.name = skeleton.name;
  document.length_unit = skeleton.length_unit;
  document.mass_unit = skeleton.mass_unit;
  document.angles_in_degrees = false;
  std::vector<int> document_index(n, -1);  // bone → its joint in the document
  std::vector<DocumentLink> end_sites;
  for (std::size_t i = 0; i < n; ++i) {
    const Bone& bone = skeleton.bones[i];
    DocumentBone joint;
    joint.bone.name = bone.name;
    joint.bone.rotations_about_own_axes = true;
    joint.root = bone.parent < 0;
    joint.bone.offset = bone.offset;
    if (bone.parent >= 0) {
      const Bone& parent = skeleton.bones[std::size_t(bone.parent)];
      joint.bone.offset += parent.direction * parent.length;
    }
    if (kinds[i].translates)
      joint.bone.dofs.insert(joint.bone.dofs.end(), {Dof::tx, Dof::ty, Dof::tz});
    if (kinds[i].rotates)
      joint.bone.dofs.insert(joint.bone.dofs.end(), {Dof::rz, Dof::ry, Dof::rx});
    document_index[i] = int(document.bones.size());
    if (bone.parent >= 0)
      document.links.push_back({document_index[std::size_t(bone.parent)], document_index[i], 0});
    document.bones.push_back(std::move(joint));
    if (child_count[i] == 0 && bone.parent >= 0) {
      DocumentBone site;
      site.bone.rotations_about_own_axes = true;
      site.bone.offset = bone.direction * bone.length;
      document.links.push_back({document_index[i], int(document.bones.size()), 0});
      end_sites.push_back(document.links.back());
      document.bones.push_back(std::move(site));
    }
  }
  name_end_sites(document, end_sites);
  return document;
}

// Each Acclaim bone's columns in a BVH frame of `bvh`: its positions, then its rotations.
void bvh_columns(const Skeleton& acclaim, const Skeleton& bvh, std::vector<BvhChannels>& kinds) {
  std::unordered_map<std::string_view, int> joint_of;
  for (std::size_t k = 0; k < bvh.bones.size(); ++k) joint_of.emplace(bvh.bones[k].name, int(k));
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    const int first = bvh.bones[std::size_t(joint_of.at(acclaim.bones[i].name))].channel_offset;
    if (kinds[i].translates) kinds[i].translation = first;
    if (kinds[i].rotates) kinds[i].rotation = first + (kinds[i].translates ? 3 : 0);
  }
}

// One Acclaim bone's channels of a frame as BVH's, into `row`; `previous` (the BVH row before,
// or empty) picks the Euler angles nearest the last frame's, so that no angle jumps by 360°.
void bone_to_bvh(const Bone& bone, const double* channels, const BvhChannels& to,
                 std::span<double> row, std::span<const double> previous) {
  const BoneChannels& kind = bone.channels;
  if (to.translation >= 0) {
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    for (int a = 0; a < 3; ++a)
      if (kind.translation[a] >= 0) t[a] = channels[kind.translation[a]];
    // kinematics.h: a root moves by t, another bone by G_p · C · t.
    const Eigen::Vector3d moved = bone.parent < 0 ? t : Eigen::Vector3d(bone.axis * t);
    for (int a = 0; a < 3; ++a) row[std::size_t(to.translation + a)] = moved[a];
  }
  if (to.rotation < 0) return;
  double angles[3];
  for (int k = 0; k < kind.rotation_count; ++k) angles[k] = channels[kind.rotation[k]];
  const std::size_t c = std::size_t(to.rotation);
  const std::array<Axis, 3> applied{Axis::x, Axis::y, Axis::z};
  // Listed z y x: column c + 0 is z (applied third), c + 2 is x (applied first).
  if (bone.axis.isIdentity(0) && kind.rotation_count == 3 && kind.rotation_axes == applied) {
    // Already x, y, z about fixed axes (CMU's root): the angles as they are, digit for digit.
    row[c] = angles[2];
    row[c + 1] = angles[1];
    row[c + 2] = angles[0];
    return;
  }
  const Eigen::Matrix3d m = euler_to_matrix(
      std::span<const double>(angles, std::size_t(kind.rotation_count)), kind.axes());
  const Eigen::Matrix3d local = bone.parent < 0
                                    ? Eigen::Matrix3d(bone.axis * m)
                                    : Eigen::Matrix3d(bone.axis * m * bone.axis_inverse);
  std::array<double, 3> near{0, 0, 0};
  if (!previous.empty()) near = {previous[c + 2], previous[c + 1], previous[c]};
  const std::array<double, 3> e = matrix_to_euler(local, applied, near);
  row[c] = e[2];
  row[c + 1] = e[1];
  row[c + 2] = e[0];
}

}  // namespace

Clip bvh_from_acclaim(const Skeleton& skeleton, const Motion& motion) {
  std::vector<BvhChannels> kinds = bvh_channels_of(skeleton);
  Clip clip;
  clip.format = ClipFormat::bvh;
  clip.skeleton = build_skeleton(bvh_document_of(skeleton, kinds));
  bvh_columns(skeleton, clip.skeleton, kinds);

  Motion& out = clip.motion;
  out.first_frame = 0;
  out.frames_per_second = motion.frames_per_second;
  out.channel_count = clip.skeleton.channel_count;
  out.channels.assign(std::size_t(motion.frame_count()) * std::size_t(out.channel_count), 0.0);
  for (int f = 0; f < motion.frame_count(); ++f) {
    const std::span<const double> in = motion.frame(f);
    const std::span<const double> previous =
        f > 0 ? std::span<const double>(out.frame(f - 1)) : std::span<const double>();
    for (std::size_t i = 0; i < kinds.size(); ++i) {
      const Bone& bone = skeleton.bones[i];
      bone_to_bvh(bone, in.data() + bone.channel_offset, kinds[i], out.frame(f), previous);
    }
  }
  return clip;
}

}  // namespace kinema
