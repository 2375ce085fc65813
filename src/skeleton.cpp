#include "kinema/skeleton.h"

#include <cctype>
#include <unordered_set>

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

}  // namespace kinema
