// Reading ASF and AMC. Both formats are line based, so the reader splits the text into
// lines and each line into tokens (views into the text: no per-token allocation), and
// checks every line against what the current section allows.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "kinema/acclaim.h"
#include "kinema/error.h"
#include "kinema/file.h"
#include "kinema/text.h"

namespace kinema {
namespace {

constexpr double deg_to_rad = std::numbers::pi / 180.0;

// Frame numbers stay well inside int, so that a motion's last number, or a warped one
// (timewarp.h caps its length), can never overflow.
constexpr int max_frame_number = 1'000'000'000;

bool is_separator(char c) {
  return c == ' ' || c == '\t' || c == ',' || c == '(' || c == ')' || c == '\r' || c == '\f' ||
         c == '\v';
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

// Lengths, positions and angles beyond this are not measurements: a figure 1e12 units from
// the origin cannot be framed in single-precision graphics (a blank image), and an angle of
// 1e300 degrees would overflow in radians and back. Refused with a clear error instead.
constexpr double max_magnitude = 1e12;

// At most this many bones in a skeleton and values in a motion (8 bytes each: 1 GiB; CMU's
// longest clips hold a few million), so that memory stays bounded however the input is made.
constexpr int max_bones = 10000;
constexpr std::size_t max_motion_values = std::size_t(1) << 27;

// No ASF or AMC line needs more: the widest is a :hierarchy line naming a bone's children.
// A longer line is an error, not a reason to grow without bound.
constexpr int max_tokens_per_line = 4096;

// One line of a file, cut into tokens (views into the text, stored in a buffer the caller
// reuses from line to line).
class Line {
 public:
  Line(const std::string& path, int number, std::string_view text,
       std::vector<std::string_view>& tokens)
      : path_(path), number_(number), text_(text), tokens_(tokens) {
    tokens.clear();
    std::size_t i = 0;
    while (true) {
      while (i < text.size() && is_separator(text[i])) ++i;
      if (i == text.size() || text[i] == '#') break;
      std::size_t j = i;
      while (j < text.size() && !is_separator(text[j]) && text[j] != '#') ++j;
      if (int(tokens.size()) == max_tokens_per_line)
        fail("more than " + std::to_string(max_tokens_per_line) + " values on one line");
      tokens.push_back(text.substr(i, j - i));
      i = j;
    }
  }

  int size() const { return int(tokens_.size()); }
  bool empty() const { return tokens_.empty(); }
  // Token i; a line's tokens are only ever read below size(), which at() enforces.
  std::string_view operator[](int i) const { return tokens_.at(std::size_t(i)); }
  std::string_view text() const { return text_; }
  int number() const { return number_; }

  [[noreturn]] void fail(const std::string& message) const { fail_at(path_, number_, message); }

  // Requires the keyword plus exactly `values` more tokens.
  void expect_values(int values) const {
    const int found = size() - 1;
    if (found < values)
      fail("too few values for " + quote((*this)[0]) + ": expected " + std::to_string(values) +
           ", found " + std::to_string(found));
    if (found > values)
      fail("too many values for " + quote((*this)[0]) + ": expected " + std::to_string(values) +
           ", found " + std::to_string(found));
  }

  double number_at(int i) const {
    const double value = limit_at(i);
    if (!std::isfinite(value)) fail(quote((*this)[i]) + " is not a finite number");
    return value;
  }

  // A length, position or angle: finite and at most max_magnitude either side of zero.
  double bounded_at(int i) const {
    const double value = number_at(i);
    if (std::abs(value) > max_magnitude)
      fail(quote((*this)[i]) +
           " is out of range: lengths and angles are at most 1e12 either side of 0");
    return value;
  }

  Eigen::Vector3d bounded_vector_at(int i) const {
    return {bounded_at(i), bounded_at(i + 1), bounded_at(i + 2)};
  }

  // A number that may also be `inf`/`-inf` (an open limit), but never NaN.
  double limit_at(int i) const {
    const std::string_view t = (*this)[i];
    double value = 0;
    if (!parse_number(t, value) || std::isnan(value)) fail(quote(t) + " is not a number");
    return value;
  }

  int integer_at(int i) const {
    const std::string_view t = (*this)[i];
    int value = 0;
    if (!parse_number(t, value)) fail(quote(t) + " is not an integer");
    return value;
  }

  Eigen::Vector3d vector_at(int i) const {
    return {number_at(i), number_at(i + 1), number_at(i + 2)};
  }

 private:
  const std::string& path_;
  int number_;
  std::string_view text_;
  const std::vector<std::string_view>& tokens_;
};

// Calls f(line) for every line of `text`, numbered from 1.
template <typename F>
void for_each_line(std::string_view text, const std::string& path, F&& f) {
  int number = 0;
  std::vector<std::string_view> tokens;
  // A UTF-8 byte order mark, as some Windows editors write, is not part of the first line.
  std::size_t start = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    ++number;
    f(Line(path, number, text.substr(start, end - start), tokens));
    start = end + 1;
  }
}

bool parse_axis_order(std::string_view token, std::array<Axis, 3>& order) {
  if (token.size() != 3) return false;
  bool seen[3] = {false, false, false};
  for (int i = 0; i < 3; ++i) {
    const char c = char(std::tolower(static_cast<unsigned char>(token[i])));
    if (c < 'x' || c > 'z' || seen[c - 'x']) return false;
    seen[c - 'x'] = true;
    order[i] = Axis(c - 'x');
  }
  return true;
}

bool parse_dof(std::string_view token, Dof& dof) {
  static constexpr std::string_view names[] = {"rx", "ry", "rz", "tx", "ty", "tz", "l"};
  for (int i = 0; i < 7; ++i)
    if (iequals(token, names[i])) {
      dof = Dof(i);
      return true;
    }
  return false;
}

// Raw ASF contents before the hierarchy orders them.
struct AsfBone {
  Bone bone;
  int line = 0;
  bool has_name = false, has_direction = false, has_length = false;
  int limits_pending = 0;  // limit pairs still to come on following lines
};

// One (min max) pair of a `limits` entry, starting at token `first`.
DofLimit limit_pair(const Line& line, int first) {
  const DofLimit limit{line.limit_at(first), line.limit_at(first + 1)};
  if (limit.min > limit.max) line.fail("limits (min max) with min above max");
  return limit;
}

enum class Section { none, version, name, units, documentation, root, bonedata, hierarchy, skin };

}  // namespace

Skeleton parse_asf(std::string_view text, const std::string& path) {
  Skeleton skeleton;
  skeleton.path = path;
  Bone root;
  root.name = "root";
  root.dofs = {Dof::tx, Dof::ty, Dof::tz, Dof::rx, Dof::ry, Dof::rz};
  std::vector<AsfBone> raw;  // bonedata in file order
  std::unordered_map<std::string, int> raw_index;
  struct Link {
    int parent, child, line;
  };
  std::vector<Link> links;

  Section section = Section::none;
  bool seen_bonedata = false, seen_hierarchy = false, seen_root = false;
  bool in_bone = false, in_hierarchy = false, hierarchy_done = false;
  double angle_scale = deg_to_rad;  // the :units angle, applied after reading
  std::vector<std::string> documentation;
  int last_line = 0;

  auto lookup_bone = [&](const Line& line, std::string_view name) {
    if (name == "root") return -1;
    const auto it = raw_index.find(std::string(name));
    if (it == raw_index.end()) line.fail("unknown bone " + quote(name) + " in :hierarchy");
    return it->second;
  };

  for_each_line(text, path, [&](const Line& line) {
    last_line = line.number();
    if (line.empty()) {
      if (section == Section::documentation) documentation.emplace_back();
      return;
    }
    const std::string_view key = line[0];
    if (key[0] == ':') {
      if (in_bone) line.fail("section " + quote(key) + " inside a bone (missing 'end')");
      if (section == Section::hierarchy && in_hierarchy)
        line.fail("section " + quote(key) + " inside :hierarchy (missing 'end')");
      if (key == ":version") {
        line.expect_values(1);
        skeleton.version = line[1];
        section = Section::version;
      } else if (key == ":name") {
        line.expect_values(1);
        skeleton.name = line[1];
        section = Section::name;
      } else if (key == ":units") {
        line.expect_values(0);
        section = Section::units;
      } else if (key == ":documentation") {
        section = Section::documentation;
        const auto rest = line.text().substr(line.text().find(":documentation") + 14);
        if (rest.find_first_not_of(" \t\r") != std::string_view::npos)
          documentation.emplace_back(rest);
      } else if (key == ":root") {
        line.expect_values(0);
        if (seen_root) line.fail("second :root section");
        seen_root = true;
        section = Section::root;
      } else if (key == ":bonedata") {
        line.expect_values(0);
        if (seen_bonedata) line.fail("second :bonedata section");
        seen_bonedata = true;
        section = Section::bonedata;
      } else if (key == ":hierarchy") {
        line.expect_values(0);
        if (seen_hierarchy) line.fail("second :hierarchy section");
        if (!seen_bonedata) line.fail(":hierarchy before :bonedata");
        seen_hierarchy = true;
        section = Section::hierarchy;
      } else if (key == ":skin") {
        section = Section::skin;  // names skin files; nothing kinema draws
      } else {
        line.fail("unknown section " + quote(key));
      }
      return;
    }

    switch (section) {
      case Section::none:
      case Section::version:
      case Section::name:
        line.fail(quote(key) + " outside any section");
      case Section::skin:
        return;
      case Section::documentation: {
        std::string_view t = line.text();
        if (!t.empty() && t.back() == '\r') t.remove_suffix(1);
        documentation.emplace_back(t);
        return;
      }
      case Section::units:
        if (key == "mass") {
          line.expect_values(1);
          skeleton.mass_unit = line.number_at(1);
        } else if (key == "length") {
          line.expect_values(1);
          skeleton.length_unit = line.number_at(1);
        } else if (key == "angle") {
          line.expect_values(1);
          if (iequals(line[1], "deg")) {
            angle_scale = deg_to_rad;
          } else if (iequals(line[1], "rad")) {
            angle_scale = 1.0;
          } else {
            line.fail("angle unit must be 'deg' or 'rad', not " + quote(line[1]));
          }
        } else {
          line.fail("unknown keyword " + quote(key) + " in :units");
        }
        return;
      case Section::root:
        if (key == "order") {
          if (line.size() < 2) line.fail("too few values for 'order'");
          if (line.size() > 7) line.fail("too many values for 'order': at most 6");
          root.dofs.clear();
          for (int i = 1; i < line.size(); ++i) {
            Dof dof;
            if (!parse_dof(line[i], dof) || dof == Dof::l)
              line.fail("unknown root channel " + quote(line[i]));
            if (std::find(root.dofs.begin(), root.dofs.end(), dof) != root.dofs.end())
              line.fail("root channel " + quote(line[i]) + " given twice");
            root.dofs.push_back(dof);
          }
        } else if (key == "axis") {
          line.expect_values(1);
          if (!parse_axis_order(line[1], root.axis_order))
            line.fail(quote(line[1]) + " is not an axis order like XYZ");
        } else if (key == "position") {
          line.expect_values(3);
          skeleton.root_position = line.bounded_vector_at(1);
        } else if (key == "orientation") {
          line.expect_values(3);
          skeleton.root_orientation_rad = line.bounded_vector_at(1);  // scaled to radians below
        } else {
          line.fail("unknown keyword " + quote(key) + " in :root");
        }
        return;
      case Section::bonedata: {
        if (!in_bone) {
          if (key != "begin") line.fail("expected 'begin' in :bonedata, found " + quote(key));
          line.expect_values(0);
          in_bone = true;
          if (int(raw.size()) + 1 >= max_bones)
            line.fail("more than " + std::to_string(max_bones) + " bones");
          raw.emplace_back();
          raw.back().line = line.number();
          return;
        }
        AsfBone& b = raw.back();
        if (b.limits_pending > 0 && key != "end" &&
            (key[0] == '-' || key[0] == '+' || key[0] == '.' || std::isdigit(key[0]) ||
             iequals(key, "inf") || iequals(key, "-inf"))) {
          // A continuation line of `limits`: one (min max) pair.
          if (line.size() != 2) line.fail("a limits line holds one (min max) pair");
          b.bone.limits.push_back(limit_pair(line, 0));
          --b.limits_pending;
          return;
        }
        if (b.limits_pending > 0)
          line.fail("too few limits: " + std::to_string(b.limits_pending) +
                    " (min max) pairs missing");
        if (key == "end") {
          line.expect_values(0);
          if (!b.has_name) fail_at(path, b.line, "bone without a 'name'");
          if (!b.has_direction)
            fail_at(path, b.line, "bone " + quote(b.bone.name) + " has no 'direction'");
          if (!b.has_length)
            fail_at(path, b.line, "bone " + quote(b.bone.name) + " has no 'length'");
          if (b.bone.name == "root" || raw_index.count(b.bone.name))
            fail_at(path, b.line, "duplicate bone name " + quote(b.bone.name));
          raw_index.emplace(b.bone.name, int(raw.size() - 1));
          in_bone = false;
        } else if (key == "id") {
          line.expect_values(1);
          b.bone.id = line.integer_at(1);
        } else if (key == "name") {
          line.expect_values(1);
          b.bone.name = line[1];
          b.has_name = true;
        } else if (key == "direction") {
          line.expect_values(3);
          // Scaled before normalising, so that neither 1e-320 nor 1e308 loses the direction.
          const Eigen::Vector3d d = line.vector_at(1);
          const double scale = d.cwiseAbs().maxCoeff();
          if (!(scale > 0)) line.fail("direction is zero");
          b.bone.direction = (d / scale).normalized();
          b.has_direction = true;
        } else if (key == "length") {
          line.expect_values(1);
          b.bone.length = line.bounded_at(1);
          if (b.bone.length < 0) line.fail("negative bone length");
          b.has_length = true;
        } else if (key == "axis") {
          line.expect_values(4);
          b.bone.axis_angles_rad = line.bounded_vector_at(1);  // scaled to radians below
          if (!parse_axis_order(line[4], b.bone.axis_order))
            line.fail(quote(line[4]) + " is not an axis order like XYZ");
        } else if (key == "dof") {
          if (line.size() < 2) line.fail("too few values for 'dof'");
          if (line.size() > 8) line.fail("too many values for 'dof': at most 7");
          b.bone.dofs.clear();
          for (int i = 1; i < line.size(); ++i) {
            Dof dof;
            if (!parse_dof(line[i], dof)) line.fail("unknown dof " + quote(line[i]));
            if (std::find(b.bone.dofs.begin(), b.bone.dofs.end(), dof) != b.bone.dofs.end())
              line.fail("dof " + quote(line[i]) + " given twice");
            b.bone.dofs.push_back(dof);
          }
        } else if (key == "limits") {
          if (b.bone.dofs.empty()) line.fail("'limits' before 'dof'");
          if (!b.bone.limits.empty()) line.fail("second 'limits'");
          if (line.size() != 3) line.fail("a limits line holds one (min max) pair");
          b.bone.limits.push_back(limit_pair(line, 1));
          b.limits_pending = int(b.bone.dofs.size()) - 1;
        } else if (key == "bodymass") {
          line.expect_values(1);
          b.bone.body_mass = line.number_at(1);
        } else if (key == "cofmass") {
          line.expect_values(1);
          b.bone.center_of_mass = b.bone.direction * line.bounded_at(1);
        } else {
          line.fail("unknown keyword " + quote(key) + " in bone data");
        }
        return;
      }
      case Section::hierarchy: {
        if (hierarchy_done) line.fail(quote(key) + " after the end of :hierarchy");
        if (!in_hierarchy) {
          if (key != "begin") line.fail("expected 'begin' in :hierarchy, found " + quote(key));
          line.expect_values(0);
          in_hierarchy = true;
          return;
        }
        if (key == "end") {
          line.expect_values(0);
          in_hierarchy = false;
          hierarchy_done = true;
          return;
        }
        if (line.size() < 2) line.fail("hierarchy line " + quote(key) + " names no children");
        const int parent = lookup_bone(line, key);
        for (int i = 1; i < line.size(); ++i) {
          const int child = lookup_bone(line, line[i]);
          if (child < 0) line.fail("'root' cannot be a child");
          if (child == parent) line.fail("bone " + quote(line[i]) + " is its own parent");
          links.push_back({parent, child, line.number()});
        }
        return;
      }
    }
  });

  if (in_bone) fail_at(path, raw.back().line, "bone without 'end'");
  if (!seen_bonedata) fail_at(path, 0, "missing :bonedata section");
  if (!seen_hierarchy) fail_at(path, 0, "missing :hierarchy section");
  if (in_hierarchy) fail_at(path, last_line, ":hierarchy without 'end'");

  // Angles to radians, axis rotations.
  skeleton.angles_in_degrees = angle_scale != 1.0;
  skeleton.root_orientation_rad *= angle_scale;
  root.axis_angles_rad = skeleton.root_orientation_rad;
  for (AsfBone& b : raw) {
    b.bone.axis_angles_rad *= angle_scale;
    for (std::size_t d = 0; d < b.bone.limits.size(); ++d)
      if (is_rotation(b.bone.dofs[d])) {
        b.bone.limits[d].min *= angle_scale;
        b.bone.limits[d].max *= angle_scale;
      }
  }

  // Parents, then a depth-first order from the root (children in hierarchy order).
  std::vector<int> parent_of(raw.size(), -2);  // -2: none yet, -1: root
  std::vector<int> parent_line(raw.size(), 0);
  std::vector<std::vector<int>> children(raw.size() + 1);  // [0] = root's, [i+1] = raw[i]'s
  for (const Link& link : links) {
    if (parent_of[link.child] != -2)
      fail_at(path, link.line,
              "bone " + quote(raw[link.child].bone.name) + " already has a parent (line " +
                  std::to_string(parent_line[link.child]) + ")");
    parent_of[link.child] = link.parent;
    parent_line[link.child] = link.line;
    children[link.parent + 1].push_back(link.child);
  }
  std::vector<int> order_to_raw;
  std::vector<int> new_index(raw.size(), -1);
  skeleton.bones.push_back(std::move(root));
  std::vector<std::pair<int, int>> stack;  // (raw index, new parent index)
  for (auto it = children[0].rbegin(); it != children[0].rend(); ++it) stack.push_back({*it, 0});
  while (!stack.empty()) {
    const auto [r, new_parent] = stack.back();
    stack.pop_back();
    new_index[r] = int(skeleton.bones.size());
    Bone bone = std::move(raw[r].bone);
    bone.parent = new_parent;
    skeleton.bones.push_back(std::move(bone));
    for (auto it = children[r + 1].rbegin(); it != children[r + 1].rend(); ++it)
      stack.push_back({*it, new_index[r]});
  }
  for (std::size_t r = 0; r < raw.size(); ++r) {
    if (new_index[r] >= 0) continue;
    if (parent_of[r] == -2)
      fail_at(path, raw[r].line,
              "bone " + quote(raw[r].bone.name) + " has no parent in :hierarchy");
    fail_at(path, parent_line[r],
            "cycle in :hierarchy: bone " + quote(raw[r].bone.name) + " is not reachable from root");
  }

  int channel = 0;
  for (Bone& bone : skeleton.bones) {
    bone.axis =
        euler_to_matrix(std::span<const double>(bone.axis_angles_rad.data(), 3), bone.axis_order);
    bone.axis_inverse = bone.axis.transpose();
    bone.channel_offset = channel;
    channel += int(bone.dofs.size());
  }
  skeleton.channel_count = channel;

  for (std::size_t i = 0; i < documentation.size(); ++i) {
    if (i) skeleton.documentation += '\n';
    skeleton.documentation += documentation[i];
  }
  while (!skeleton.documentation.empty() &&
         std::isspace(static_cast<unsigned char>(skeleton.documentation.back())))
    skeleton.documentation.pop_back();
  return skeleton;
}

Motion parse_amc(std::string_view text, const std::string& path, const Skeleton& skeleton) {
  Motion motion;
  motion.channel_count = skeleton.channel_count;
  std::unordered_map<std::string_view, int> bone_index;
  for (std::size_t i = 0; i < skeleton.bones.size(); ++i)
    bone_index.emplace(skeleton.bones[i].name, int(i));
  // Which channels hold angles, to scale them once per frame.
  std::vector<char> is_angle(skeleton.channel_count, 0);
  for (const Bone& bone : skeleton.bones)
    for (std::size_t d = 0; d < bone.dofs.size(); ++d)
      is_angle[bone.channel_offset + d] = is_rotation(bone.dofs[d]);

  double angle_scale = skeleton.angles_in_degrees ? deg_to_rad : 1.0;
  int angle_keyword_line = 0;  // where :DEGREES or :RADIANS was, if anywhere
  bool in_frames = false;
  int frame_number = 0;
  std::vector<int> seen_in_frame(skeleton.bones.size(), -1);  // last frame index a bone appeared
  motion.channels.reserve(std::min(text.size() / 8, max_motion_values));

  for_each_line(text, path, [&](const Line& line) {
    if (line.empty()) return;
    const std::string_view key = line[0];
    if (key[0] == ':') {
      if (in_frames) line.fail("keyword " + quote(key) + " after the first frame");
      line.expect_values(0);
      const bool degrees = iequals(key, ":DEGREES");
      if (iequals(key, ":FULLY-SPECIFIED")) {
      } else if (degrees || iequals(key, ":RADIANS")) {
        if (angle_keyword_line)
          line.fail("second angle unit (the first is on line " +
                    std::to_string(angle_keyword_line) + ")");
        angle_keyword_line = line.number();
        angle_scale = degrees ? deg_to_rad : 1.0;
      } else {
        line.fail("unknown keyword " + quote(key));
      }
      return;
    }
    const bool numeric =
        std::isdigit(static_cast<unsigned char>(key[0])) || (key[0] == '-' && key.size() > 1);
    if (line.size() == 1 && numeric) {
      const int number = line.integer_at(0);
      if (number < -max_frame_number || number > max_frame_number)
        line.fail("frame number " + std::string(key) + " is out of range (at most " +
                  std::to_string(max_frame_number) + " either side of 0)");
      if (in_frames && number != frame_number + 1)
        line.fail("frame " + std::to_string(number) + " follows frame " +
                  std::to_string(frame_number) + " (frame numbers must increase by one)");
      if (!in_frames) motion.first_frame = number;
      in_frames = true;
      frame_number = number;
      if (motion.channels.size() + skeleton.channel_count > max_motion_values)
        line.fail("the motion is too long: more than " +
                  std::to_string(max_motion_values / std::max(skeleton.channel_count, 1)) +
                  " frames of " + std::to_string(skeleton.channel_count) + " channels");
      motion.channels.resize(motion.channels.size() + skeleton.channel_count, 0.0);
      return;
    }
    const auto it = bone_index.find(key);
    if (it == bone_index.end()) {
      if (numeric) line.fail("a frame number stands alone on its line");
      line.fail("bone " + quote(key) + " is not in the skeleton " + skeleton.path);
    }
    if (!in_frames) line.fail("bone data before the first frame number");
    const Bone& bone = skeleton.bones[it->second];
    const int values = line.size() - 1;
    if (values != int(bone.dofs.size()))
      line.fail(std::string(values < int(bone.dofs.size()) ? "too few" : "too many") +
                " values for bone " + quote(bone.name) + ": expected " +
                std::to_string(bone.dofs.size()) + ", found " + std::to_string(values));
    const int frame_index = frame_number - motion.first_frame;
    if (seen_in_frame[it->second] == frame_index)
      line.fail("bone " + quote(bone.name) + " appears twice in frame " +
                std::to_string(frame_number));
    seen_in_frame[it->second] = frame_index;
    double* out = motion.channels.data() + motion.channels.size() - skeleton.channel_count +
                  bone.channel_offset;
    for (int v = 0; v < values; ++v) {
      if (!is_angle[bone.channel_offset + v]) {
        out[v] = line.bounded_at(v + 1);
        continue;
      }
      // Bounded in degrees whatever the file's unit, so that the writer can give it back
      // in either unit.
      out[v] = line.number_at(v + 1) * angle_scale;
      if (std::abs(out[v]) > max_magnitude * deg_to_rad)
        line.fail(quote(line[v + 1]) +
                  " is out of range: angles are at most 1e12 degrees either side of 0");
    }
  });
  if (!in_frames) fail_at(path, 0, "no frames in motion");
  return motion;
}

Skeleton read_asf(const std::string& path) { return parse_asf(read_file(path), path); }

Motion read_amc(const std::string& path, const Skeleton& skeleton) {
  return parse_amc(read_file(path), path, skeleton);
}

}  // namespace kinema
