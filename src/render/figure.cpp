#include "kinema/render/figure.h"

#include <algorithm>
#include <cctype>
#include <string>
#include <unordered_set>

namespace kinema::render {

double default_bone_radius(double figure_height) { return 0.022 * figure_height; }

std::vector<BodySide> body_sides(const Skeleton& skeleton) {
  std::unordered_set<std::string> names;
  for (const Bone& bone : skeleton.bones) names.insert(bone.name);
  auto starts_with = [](std::string_view s, std::string_view prefix) {
    return s.size() > prefix.size() && s.substr(0, prefix.size()) == prefix;
  };
  auto ends_with = [](std::string_view s, std::string_view suffix) {
    return s.size() > suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
  };
  std::vector<BodySide> sides;
  sides.reserve(skeleton.bones.size());
  for (const Bone& bone : skeleton.bones) {
    const std::string_view n = bone.name;
    BodySide side = BodySide::centre;
    if (starts_with(n, "Left") || starts_with(n, "left")) {
      side = BodySide::left;
    } else if (starts_with(n, "Right") || starts_with(n, "right")) {
      side = BodySide::right;
    } else if (starts_with(n, "l_") || starts_with(n, "L_") || ends_with(n, "_l") ||
               ends_with(n, "_L") || ends_with(n, "_l_end") || ends_with(n, "_L_end")) {
      side = BodySide::left;
    } else if (starts_with(n, "r_") || starts_with(n, "R_") || ends_with(n, "_r") ||
               ends_with(n, "_R") || ends_with(n, "_r_end") || ends_with(n, "_R_end")) {
      side = BodySide::right;
    } else if (n.size() > 1 && (n[0] == 'l' || n[0] == 'r' || n[0] == 'L' || n[0] == 'R')) {
      const bool left = std::tolower(static_cast<unsigned char>(n[0])) == 'l';
      std::string mirrored(n);
      mirrored[0] = char(n[0] == 'l' ? 'r' : n[0] == 'r' ? 'l' : n[0] == 'L' ? 'R' : 'L');
      if (names.count(mirrored)) side = left ? BodySide::left : BodySide::right;
    }
    sides.push_back(side);
  }
  return sides;
}

std::vector<int> offset_parents(const Skeleton& skeleton) {
  std::vector<int> parents(skeleton.bones.size(), -1);
  for (std::size_t i = 0; i < skeleton.bones.size(); ++i) {
    const Bone& bone = skeleton.bones[i];
    if (bone.parent >= 0 && bone.offset != Eigen::Vector3d::Zero()) parents[i] = bone.parent;
  }
  return parents;
}

namespace {
Color side_color(BodySide side, const FigureStyle& style) {
  switch (side) {
    case BodySide::left:
      return style.left;
    case BodySide::right:
      return style.right;
    case BodySide::centre:
      break;
  }
  return style.centre;
}

// Joints a shade lighter than their bones, so that the articulation reads.
Color lighter(const Color& c) { return mix(c, {1, 1, 1}, 0.22f); }
}  // namespace

Figure make_figure(std::span<const Eigen::Vector3d> starts, std::span<const Eigen::Vector3d> tips,
                   std::span<const BodySide> sides, const std::vector<bool>& joints,
                   std::span<const int> linked, const FigureStyle& style, double bone_radius) {
  Figure figure;
  figure.opacity = style.opacity;
  figure.capsules.reserve(2 * tips.size());
  const float radius = float(bone_radius);
  const float joint_radius = float(bone_radius * style.joint_radius_scale);
  for (std::size_t i = 0; i < tips.size(); ++i) {
    const Color color = side_color(sides[i], style);
    if (linked[i] >= 0) {
      const Eigen::Vector3d& from = tips[std::size_t(linked[i])];
      if ((starts[i] - from).norm() > 1e-9)
        figure.capsules.push_back({from.cast<float>(), starts[i].cast<float>(), radius, color});
    }
    if ((tips[i] - starts[i]).norm() > 1e-9) {
      figure.capsules.push_back({starts[i].cast<float>(), tips[i].cast<float>(), radius, color});
    }
    if (joints[i]) {
      const Eigen::Vector3f at = tips[i].cast<float>();
      figure.capsules.push_back({at, at, joint_radius, lighter(color)});
    }
  }
  return figure;
}

}  // namespace kinema::render
