// Reading ASF and AMC. Both formats are line based, so the reader splits the text into
// lines and each line into tokens (views into the text: no per-token allocation), and
// checks every line against what the current section allows.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <unordered_map>

#include "amc_frame_rate.h"
#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/file_kind.h"
#include "kinema/base/line_reader.h"
#include "kinema/base/text.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/mocap/skeleton_builder.h"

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

// Lengths, positions and angles beyond this are not measurements: a figure 1e12 units from
// the origin cannot be framed in single-precision graphics (a blank image), and an angle of
// 1e300 degrees would overflow in radians and back. Refused with a clear error instead.
constexpr double max_magnitude = 1e12;

// At most this many values in a motion (8 bytes each: 1 GiB; CMU's longest clips hold a few
// million), so that memory stays bounded however the input is made (skeleton_builder.h
// bounds the bones).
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

  [[noreturn]] void fail(const std::string& message) const {
    if (!frame_) fail_at(path_, number_, message);
    fail_at(path_, number_, "frame " + std::to_string(*frame_) + ": " + message);
  }
  // The AMC frame the line belongs to, named by every message about it: a frame's lines are
  // many, and a line number alone does not say which frame of a long file is damaged.
  void set_frame(int frame) { frame_ = frame; }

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
  std::optional<int> frame_;
};

// Calls f(line) for every line of `text`, numbered from 1.
template <typename F>
void for_each_line(std::string_view text, const std::string& path, F&& f) {
  std::vector<std::string_view> tokens;
  for (LineReader lines(text); lines.next();) f(Line(path, lines.number(), lines.line(), tokens));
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
    if (equal_ignoring_case(token, names[i])) {
      dof = Dof(i);
      return true;
    }
  return false;
}

// One (min max) pair of a `limits` entry, starting at token `first`.
DofLimit limit_pair(const Line& line, int first) {
  const DofLimit limit{line.limit_at(first), line.limit_at(first + 1)};
  if (limit.min > limit.max) line.fail("limits (min max) with min above max");
  return limit;
}

enum class Section { none, version, name, units, documentation, root, bonedata, hierarchy, skin };

// Reads an ASF into a SkeletonDocument line by line: the section keywords here, each
// section's lines in a function of its own. Document bone 0 is the root.
class AsfReader {
 public:
  explicit AsfReader(const std::string& path) {
    document_.path = path;
    DocumentBone root;
    root.bone.name = "root";
    root.bone.dofs = {Dof::tx, Dof::ty, Dof::tz, Dof::rx, Dof::ry, Dof::rz};
    root.root = true;
    document_.bones.push_back(std::move(root));
  }

  void line(const Line& line) {
    last_line_ = line.number();
    if (line.empty()) {
      if (section_ == Section::documentation) documentation_.emplace_back();
      return;
    }
    if (line[0][0] == ':') return section(line);
    switch (section_) {
      case Section::none:
      case Section::version:
      case Section::name:
        line.fail(quote(line[0]) + " outside any section");
      case Section::skin:
        return;  // names skin files; nothing kinema draws
      case Section::documentation:
        return documentation(line);
      case Section::units:
        return units(line);
      case Section::root:
        return root(line);
      case Section::bonedata:
        return bone_data(line);
      case Section::hierarchy:
        return hierarchy(line);
    }
  }

  SkeletonDocument finish() {
    const std::string& path = document_.path;
    if (in_bone_) fail_at(path, document_.bones.back().line, "bone without 'end'");
    if (!seen_bonedata_) fail_at(path, 0, "missing :bonedata section");
    if (!seen_hierarchy_) fail_at(path, 0, "missing :hierarchy section");
    if (in_hierarchy_) fail_at(path, last_line_, ":hierarchy without 'end'");
    document_.bones[0].bone.axis_angles_rad = document_.root_orientation;
    for (std::size_t i = 0; i < documentation_.size(); ++i) {
      if (i) document_.documentation += '\n';
      document_.documentation += documentation_[i];
    }
    while (!document_.documentation.empty() &&
           std::isspace(static_cast<unsigned char>(document_.documentation.back())))
      document_.documentation.pop_back();
    return std::move(document_);
  }

 private:
  // A line starting with ':'.
  void section(const Line& line) {
    const std::string_view key = line[0];
    if (in_bone_) line.fail("section " + quote(key) + " inside a bone (missing 'end')");
    if (section_ == Section::hierarchy && in_hierarchy_)
      line.fail("section " + quote(key) + " inside :hierarchy (missing 'end')");
    if (key == ":version") {
      line.expect_values(1);
      document_.version = line[1];
      section_ = Section::version;
    } else if (key == ":name") {
      // Some exporters leave the name empty.
      if (line.size() > 2) line.expect_values(1);
      document_.name = line.size() > 1 ? line[1] : std::string_view();
      section_ = Section::name;
    } else if (key == ":units") {
      line.expect_values(0);
      section_ = Section::units;
    } else if (key == ":documentation") {
      section_ = Section::documentation;
      const auto rest = line.text().substr(line.text().find(":documentation") + 14);
      if (rest.find_first_not_of(" \t\r") != std::string_view::npos)
        documentation_.emplace_back(rest);
    } else if (key == ":root") {
      line.expect_values(0);
      if (seen_root_) line.fail("second :root section");
      seen_root_ = true;
      section_ = Section::root;
    } else if (key == ":bonedata") {
      line.expect_values(0);
      if (seen_bonedata_) line.fail("second :bonedata section");
      seen_bonedata_ = true;
      section_ = Section::bonedata;
    } else if (key == ":hierarchy") {
      line.expect_values(0);
      if (seen_hierarchy_) line.fail("second :hierarchy section");
      if (!seen_bonedata_) line.fail(":hierarchy before :bonedata");
      seen_hierarchy_ = true;
      section_ = Section::hierarchy;
    } else if (key == ":skin") {
      section_ = Section::skin;
    } else {
      line.fail("unknown section " + quote(key));
    }
  }

  void documentation(const Line& line) { documentation_.emplace_back(line.text()); }

  void units(const Line& line) {
    const std::string_view key = line[0];
    if (key == "mass") {
      line.expect_values(1);
      document_.mass_unit = line.number_at(1);
    } else if (key == "length") {
      line.expect_values(1);
      document_.length_unit = line.number_at(1);
    } else if (key == "angle") {
      line.expect_values(1);
      if (equal_ignoring_case(line[1], "deg")) {
        document_.angles_in_degrees = true;
      } else if (equal_ignoring_case(line[1], "rad")) {
        document_.angles_in_degrees = false;
      } else {
        line.fail("angle unit must be 'deg' or 'rad', not " + quote(line[1]));
      }
    } else {
      line.fail("unknown keyword " + quote(key) + " in :units");
    }
  }

  void root(const Line& line) {
    const std::string_view key = line[0];
    Bone& root = document_.bones[0].bone;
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
      root.offset = line.bounded_vector_at(1);
    } else if (key == "orientation") {
      line.expect_values(3);
      document_.root_orientation = line.bounded_vector_at(1);  // scaled to radians by the builder
    } else {
      line.fail("unknown keyword " + quote(key) + " in :root");
    }
  }

  void bone_data(const Line& line) {
    const std::string_view key = line[0];
    if (!in_bone_) return begin_bone(line);
    DocumentBone& b = document_.bones.back();
    if (limits_pending_ > 0 && key != "end" &&
        (key[0] == '-' || key[0] == '+' || key[0] == '.' || std::isdigit(key[0]) ||
         equal_ignoring_case(key, "inf") || equal_ignoring_case(key, "-inf"))) {
      // A continuation line of `limits`: one (min max) pair.
      if (line.size() != 2) line.fail("a limits line holds one (min max) pair");
      b.bone.limits.push_back(limit_pair(line, 0));
      --limits_pending_;
      return;
    }
    if (limits_pending_ > 0)
      line.fail("too few limits: " + std::to_string(limits_pending_) + " (min max) pairs missing");
    if (key == "end") return end_bone(line, b);
    bone_keyword(line, b.bone);
  }

  void begin_bone(const Line& line) {
    if (line[0] != "begin") line.fail("expected 'begin' in :bonedata, found " + quote(line[0]));
    line.expect_values(0);
    in_bone_ = true;
    if (int(document_.bones.size()) >= max_skeleton_bones)
      line.fail("more than " + std::to_string(max_skeleton_bones) + " bones");
    document_.bones.emplace_back();
    document_.bones.back().line = line.number();
    has_name_ = has_direction_ = has_length_ = false;
    limits_pending_ = 0;
  }

  void end_bone(const Line& line, const DocumentBone& b) {
    line.expect_values(0);
    const std::string& path = document_.path;
    if (!has_name_) fail_at(path, b.line, "bone without a 'name'");
    if (!has_direction_)
      fail_at(path, b.line, "bone " + quote(b.bone.name) + " has no 'direction'");
    if (!has_length_) fail_at(path, b.line, "bone " + quote(b.bone.name) + " has no 'length'");
    // Here rather than only in the builder: :hierarchy names bones, and must not find the
    // wrong one of two.
    if (b.bone.name == "root" || index_.count(b.bone.name))
      fail_at(path, b.line, "duplicate bone name " + quote(b.bone.name));
    index_.emplace(b.bone.name, int(document_.bones.size() - 1));
    in_bone_ = false;
  }

  // A keyword line of the open bone, between `begin` and `end`.
  void bone_keyword(const Line& line, Bone& bone) {
    const std::string_view key = line[0];
    if (key == "id") {
      line.expect_values(1);
      bone.id = line.integer_at(1);
    } else if (key == "name") {
      line.expect_values(1);
      bone.name = line[1];
      has_name_ = true;
    } else if (key == "direction") {
      line.expect_values(3);
      // Scaled before normalising, so that neither 1e-320 nor 1e308 loses the direction.
      // `direction 0 0 0` is a dummy bone of zero length (some exporters write them to
      // group others): its tip is its start, so it passes its parent's transform on.
      const Eigen::Vector3d d = line.vector_at(1);
      const double scale = d.cwiseAbs().maxCoeff();
      bone.direction =
          scale > 0 ? Eigen::Vector3d(d / scale).normalized() : Eigen::Vector3d::Zero();
      has_direction_ = true;
    } else if (key == "length") {
      line.expect_values(1);
      bone.length = line.bounded_at(1);
      if (bone.length < 0) line.fail("negative bone length");
      has_length_ = true;
    } else if (key == "axis") {
      line.expect_values(4);
      bone.axis_angles_rad = line.bounded_vector_at(1);  // scaled to radians by the builder
      if (!parse_axis_order(line[4], bone.axis_order))
        line.fail(quote(line[4]) + " is not an axis order like XYZ");
    } else if (key == "dof") {
      dofs(line, bone);
    } else if (key == "limits") {
      if (bone.dofs.empty()) line.fail("'limits' before 'dof'");
      if (!bone.limits.empty()) line.fail("second 'limits'");
      if (line.size() != 3) line.fail("a limits line holds one (min max) pair");
      bone.limits.push_back(limit_pair(line, 1));
      limits_pending_ = int(bone.dofs.size()) - 1;
    } else if (key == "bodymass") {
      line.expect_values(1);
      bone.body_mass = line.number_at(1);
    } else if (key == "cofmass") {
      line.expect_values(1);
      bone.center_of_mass = bone.direction * line.bounded_at(1);
    } else {
      line.fail("unknown keyword " + quote(key) + " in bone data");
    }
  }

  void dofs(const Line& line, Bone& bone) {
    if (line.size() < 2) line.fail("too few values for 'dof'");
    if (line.size() > 8) line.fail("too many values for 'dof': at most 7");
    bone.dofs.clear();
    for (int i = 1; i < line.size(); ++i) {
      Dof dof;
      if (!parse_dof(line[i], dof)) line.fail("unknown dof " + quote(line[i]));
      if (std::find(bone.dofs.begin(), bone.dofs.end(), dof) != bone.dofs.end())
        line.fail("dof " + quote(line[i]) + " given twice");
      bone.dofs.push_back(dof);
    }
  }

  // The document index of the bone `name` names (0 for the root).
  int lookup_bone(const Line& line, std::string_view name) const {
    if (name == "root") return 0;
    const auto it = index_.find(std::string(name));
    if (it == index_.end()) line.fail("unknown bone " + quote(name) + " in :hierarchy");
    return it->second;
  }

  void hierarchy(const Line& line) {
    const std::string_view key = line[0];
    if (hierarchy_done_) line.fail(quote(key) + " after the end of :hierarchy");
    if (!in_hierarchy_) {
      if (key != "begin") line.fail("expected 'begin' in :hierarchy, found " + quote(key));
      line.expect_values(0);
      in_hierarchy_ = true;
      return;
    }
    if (key == "end") {
      line.expect_values(0);
      in_hierarchy_ = false;
      hierarchy_done_ = true;
      return;
    }
    if (line.size() < 2) line.fail("hierarchy line " + quote(key) + " names no children");
    const int parent = lookup_bone(line, key);
    for (int i = 1; i < line.size(); ++i) {
      const int child = lookup_bone(line, line[i]);
      if (child == 0) line.fail("'root' cannot be a child");
      if (child == parent) line.fail("bone " + quote(line[i]) + " is its own parent");
      document_.links.push_back({parent, child, line.number()});
    }
  }

  SkeletonDocument document_;
  std::unordered_map<std::string, int> index_;  // bone name → document index
  std::vector<std::string> documentation_;
  Section section_ = Section::none;
  bool seen_bonedata_ = false, seen_hierarchy_ = false, seen_root_ = false;
  bool in_bone_ = false, in_hierarchy_ = false, hierarchy_done_ = false;
  bool has_name_ = false, has_direction_ = false, has_length_ = false;  // of the open bone
  int limits_pending_ = 0;  // limit pairs of the open bone still to come on following lines
  int last_line_ = 0;
};

}  // namespace

SkeletonDocument read_asf_document(std::string_view text, const std::string& path) {
  check_file_kind(text, path, FileKind::asf);
  AsfReader reader(path);
  for_each_line(text, path, [&](const Line& line) { reader.line(line); });
  return reader.finish();
}

Skeleton parse_asf(std::string_view text, const std::string& path) {
  return build_skeleton(read_asf_document(text, path));
}

namespace {

// A value the skeleton has no channel for (a bone without DOFs, or a rotation that
// :FORCE-ALL-JOINTS-BE-3DOF adds to a skeleton read without it) is accepted when it is zero
// to within this, in the file's unit: what a conversion to Euler angles and back leaves, far
// below anything a picture shows.
constexpr double max_unused_value = 1e-6;

constexpr std::string_view force_3dof_keyword = ":FORCE-ALL-JOINTS-BE-3DOF";

// How many values a bone's line holds in the file, and where they go: the first `channels`
// into the bone's channels in DOF order, the rest (rotations the skeleton lacks) must be zero.
// A bone without DOFs may be given any number of values up to 7, all zero.
struct BoneLayout {
  int values = 0;
  int channels = 0;
  bool any_count = false;
};

std::vector<BoneLayout> bone_layouts(const Skeleton& skeleton, bool force_3dof) {
  std::vector<BoneLayout> layouts;
  layouts.reserve(skeleton.bones.size());
  for (const Bone& bone : skeleton.bones) {
    const int dofs = int(bone.dofs.size());
    BoneLayout l;
    if (dofs == 0) {
      l.any_count = true;
    } else if (skeleton.all_joints_3dof) {
      l.channels = l.values = force_3dof ? dofs : dofs - bone.forced_rotations;
    } else {
      l.channels = dofs;
      l.values = dofs + (force_3dof ? 3 - bone.channels.rotation_count : 0);
    }
    layouts.push_back(l);
  }
  return layouts;
}

// The DOF a bone's `value`th value in a :FORCE-ALL-JOINTS-BE-3DOF file stands for when it is
// past the bone's own: the rotations it lacks, in the order x, y, z (mocapPlayer's
// Skeleton::enableAllRotationalDOFs appends them so).
std::string_view missing_rotation_name(const Bone& bone, int value) {
  int k = value - int(bone.dofs.size());
  for (Dof dof : {Dof::rx, Dof::ry, Dof::rz}) {
    if (std::find(bone.dofs.begin(), bone.dofs.end(), dof) != bone.dofs.end()) continue;
    if (k-- == 0) return dof_name(dof);
  }
  return "?";
}

// "5-9, 12, 300": frame numbers from (first, last) frame index ranges, at most `shown` of them.
std::string frame_ranges_text(const std::vector<std::pair<int, int>>& ranges, int first_frame) {
  constexpr std::size_t shown = 8;
  std::string text;
  for (std::size_t i = 0; i < ranges.size() && i < shown; ++i) {
    if (i) text += ", ";
    text += std::to_string(first_frame + ranges[i].first);
    if (ranges[i].second > ranges[i].first)
      text += "-" + std::to_string(first_frame + ranges[i].second);
  }
  if (ranges.size() > shown) text += " and " + std::to_string(ranges.size() - shown) + " more";
  return text;
}

}  // namespace

bool amc_forces_all_joints_3dof(std::string_view text) {
  bool found = false;
  bool in_header = true;
  for (LineReader lines(text); in_header && lines.next();) {
    // Only the header's keyword lines: a frame line ends the search.
    const std::string_view line = lines.line().substr(0, 4096);
    const std::size_t first = line.find_first_not_of(" \t\r,()");
    if (first == std::string_view::npos || line[first] == '#') continue;
    if (line[first] != ':') {
      in_header = false;
      continue;
    }
    const std::size_t last = line.find_first_of(" \t\r#", first);
    found |= equal_ignoring_case(line.substr(first, last - first), force_3dof_keyword);
  }
  return found;
}

Skeleton force_all_joints_3dof(Skeleton skeleton) {
  if (skeleton.all_joints_3dof) return skeleton;
  skeleton.all_joints_3dof = true;
  int channel = 0;
  for (Bone& bone : skeleton.bones) {
    // mocapPlayer leaves a bone without DOFs as it is (enableAllRotationalDOFs).
    if (!bone.dofs.empty()) {
      for (Dof dof : {Dof::rx, Dof::ry, Dof::rz}) {
        if (std::find(bone.dofs.begin(), bone.dofs.end(), dof) != bone.dofs.end()) continue;
        bone.dofs.push_back(dof);
        if (!bone.limits.empty()) bone.limits.push_back({});
        ++bone.forced_rotations;
      }
    }
    bone.channel_offset = channel;
    bone.channels = classify_channels(bone);
    channel += int(bone.dofs.size());
  }
  skeleton.channel_count = channel;
  return skeleton;
}

namespace {

// The line number of the last line with anything on it (0 when there is none): with
// MotionReadOptions::lenient, a file cut there loses that line.
int last_content_line(std::string_view text) {
  const std::size_t content_end = text.find_last_not_of(" \t\r\n");
  if (content_end == std::string_view::npos) return 0;
  return int(std::count(text.begin(), text.begin() + std::ptrdiff_t(content_end), '\n')) + 1;
}

// Reads an AMC against its skeleton line by line: the header's keywords, the frame numbers
// and the bones' lines each in a function of their own, then the bones missing from some
// frames (an error, or held at their previous values when lenient).
class AmcReader {
 public:
  AmcReader(std::string_view text, const std::string& path, const Skeleton& skeleton,
            const MotionReadOptions& options, std::vector<std::string>* warnings)
      : path_(path),
        skeleton_(skeleton),
        options_(options),
        warnings_(warnings),
        layouts_(bone_layouts(skeleton, false)),
        angle_scale_(skeleton.angles_in_degrees ? deg_to_rad : 1.0),
        seen_in_frame_(skeleton.bones.size(), -1),
        missing_(skeleton.bones.size()),
        last_content_line_(last_content_line(text)) {
    motion_.channel_count = skeleton.channel_count;
    for (std::size_t i = 0; i < skeleton.bones.size(); ++i)
      bone_index_.emplace(skeleton.bones[i].name, int(i));
    is_angle_.assign(std::size_t(skeleton.channel_count), 0);
    for (const Bone& bone : skeleton.bones)
      for (std::size_t d = 0; d < bone.dofs.size(); ++d)
        is_angle_[std::size_t(bone.channel_offset) + d] = is_rotation(bone.dofs[d]);
    motion_.channels.reserve(std::min(text.size() / 8, max_motion_values));
  }

  void line(const Line& line) {
    if (!options_.lenient || line.number() != last_content_line_) return read_line(line);
    try {
      read_line(line);
    } catch (const InputError& e) {
      leave_out_last_line(line, e);
    }
  }

  Motion finish() {
    if (!in_frames_) fail_at(path_, 0, "no frames in motion");
    close_frame();
    const int worst_bone = check_missing_bones();
    if (worst_bone >= 0 && !options_.lenient) fail_missing_bone(worst_bone);
    return std::move(motion_);
  }

 private:
  void read_line(const Line& line) {
    if (line.empty()) {  // blank, or a comment: kinema's records the frame rate
      if (const auto rate = read_frame_rate_comment(line.text(), path_, line.number()))
        motion_.frames_per_second = *rate;
      return;
    }
    const std::string_view key = line[0];
    if (key[0] == ':') return keyword(line);
    const bool numeric =
        std::isdigit(static_cast<unsigned char>(key[0])) || (key[0] == '-' && key.size() > 1);
    if (line.size() == 1 && numeric) return frame_number(line);
    const auto it = bone_index_.find(key);
    if (it == bone_index_.end()) {
      if (numeric) line.fail("a frame number stands alone on its line");
      line.fail("bone " + quote(key) + " is not in the skeleton " + skeleton_.path);
    }
    if (!in_frames_) line.fail("bone data before the first frame number");
    Line in_frame = line;  // a copy, to name the frame
    in_frame.set_frame(frame_number_);
    bone_line(in_frame, it->second);
  }

  // The last line, cut short (lenient): left out, with a warning that says why.
  void leave_out_last_line(const Line& line, const InputError& e) {
    if (!warnings_) return;
    std::string why = e.what();
    const std::string prefix = path_ + ":" + std::to_string(line.number()) + ": ";
    if (why.rfind(prefix, 0) == 0) why.erase(0, prefix.size());
    warnings_->push_back(prefix + "the last line, cut short, is left out (" + why + ")");
  }

  // A line starting with ':', before the first frame.
  void keyword(const Line& line) {
    const std::string_view key = line[0];
    if (in_frames_) line.fail("keyword " + quote(key) + " after the first frame");
    line.expect_values(0);
    const bool degrees = equal_ignoring_case(key, ":DEGREES");
    if (equal_ignoring_case(key, ":FULLY-SPECIFIED")) {
    } else if (equal_ignoring_case(key, force_3dof_keyword)) {
      layouts_ = bone_layouts(skeleton_, true);
    } else if (degrees || equal_ignoring_case(key, ":RADIANS")) {
      if (angle_keyword_line_)
        line.fail("second angle unit (the first is on line " + std::to_string(angle_keyword_line_) +
                  ")");
      angle_keyword_line_ = line.number();
      angle_scale_ = degrees ? deg_to_rad : 1.0;
    } else {
      line.fail("unknown keyword " + quote(key));
    }
  }

  // A frame number alone on its line: the frame before it closes, this one starts at zeros.
  void frame_number(const Line& line) {
    const int number = line.integer_at(0);
    if (number < -max_frame_number || number > max_frame_number)
      line.fail("frame number " + std::string(line[0]) + " is out of range (at most " +
                std::to_string(max_frame_number) + " either side of 0)");
    if (in_frames_ && number != frame_number_ + 1)
      line.fail("frame " + std::to_string(number) + " follows frame " +
                std::to_string(frame_number_) + " (frame numbers must increase by one)");
    const int channels = skeleton_.channel_count;
    if (motion_.channels.size() + std::size_t(channels) > max_motion_values)
      line.fail("the motion is too long: more than " +
                std::to_string(max_motion_values / std::size_t(std::max(channels, 1))) +
                " frames of " + std::to_string(channels) + " channels");
    if (in_frames_) close_frame();
    if (!in_frames_) motion_.first_frame = number;
    in_frames_ = true;
    frame_number_ = number;
    frame_lines_.push_back(line.number());
    motion_.channels.resize(motion_.channels.size() + std::size_t(channels), 0.0);
  }

  // A bone's line in the current frame. Read whole before anything is stored, so that a
  // line given up (lenient) leaves no trace.
  void bone_line(const Line& line, int bone_index) {
    const Bone& bone = skeleton_.bones[std::size_t(bone_index)];
    const BoneLayout& layout = layouts_[std::size_t(bone_index)];
    check_value_count(line, bone, layout);
    const int frame_index = frame_number_ - motion_.first_frame;
    if (seen_in_frame_[std::size_t(bone_index)] == frame_index)
      line.fail("bone " + quote(bone.name) + " appears twice in this frame");
    const std::array<double, 8> values = channel_values(line, bone, layout);
    check_unused_values(line, bone, layout);
    seen_in_frame_[std::size_t(bone_index)] = frame_index;
    double* out = motion_.channels.data() + motion_.channels.size() -
                  std::size_t(skeleton_.channel_count) + bone.channel_offset;
    std::copy(values.begin(), values.begin() + layout.channels, out);
  }

  void check_value_count(const Line& line, const Bone& bone, const BoneLayout& layout) const {
    const int values = line.size() - 1;
    // A value cut short ("thorax 5.77392 -") is a bad number before it is a short count.
    if (values != layout.values)
      for (int v = 1; v <= values; ++v) line.limit_at(v);
    if (layout.any_count && values > 7)
      line.fail("too many values for bone " + quote(bone.name) +
                ", which has no DOFs: expected at most 7 zeros, found " + std::to_string(values));
    if (!layout.any_count && values != layout.values)
      line.fail(std::string(values < layout.values ? "too few" : "too many") + " values for bone " +
                quote(bone.name) + ": expected " + std::to_string(layout.values) + ", found " +
                std::to_string(values));
  }

  // The values of the bone's channels, angles in radians.
  std::array<double, 8> channel_values(const Line& line, const Bone& bone,
                                       const BoneLayout& layout) const {
    std::array<double, 8> read{};
    for (int v = 0; v < layout.channels; ++v) {
      if (!is_angle_[std::size_t(bone.channel_offset + v)]) {
        read[std::size_t(v)] = line.bounded_at(v + 1);
        continue;
      }
      // Bounded in degrees whatever the file's unit, so that the writer can give it back
      // in either unit.
      read[std::size_t(v)] = line.number_at(v + 1) * angle_scale_;
      if (std::abs(read[std::size_t(v)]) > max_magnitude * deg_to_rad)
        line.fail(quote(line[v + 1]) +
                  " is out of range: angles are at most 1e12 degrees either side of 0");
    }
    return read;
  }

  // The values past the bone's channels: zero, or an error naming what they would set.
  void check_unused_values(const Line& line, const Bone& bone, const BoneLayout& layout) const {
    for (int v = layout.channels; v < line.size() - 1; ++v) {
      if (std::abs(line.number_at(v + 1)) <= max_unused_value) continue;
      if (bone.dofs.empty())
        line.fail("bone " + quote(bone.name) + " has no DOFs in " + skeleton_.path +
                  ", but is given " + quote(line[v + 1]) + " (only zeros are accepted)");
      line.fail("bone " + quote(bone.name) + " has no " +
                std::string(missing_rotation_name(bone, v)) + " in " + skeleton_.path + ", but " +
                std::string(force_3dof_keyword) + " gives it " + quote(line[v + 1]) +
                " (read the skeleton through force_all_joints_3dof to keep it)");
    }
  }

  // Adds the current frame to the ranges of the bones with DOFs it did not give.
  void close_frame() {
    const int index = int(frame_lines_.size()) - 1;
    for (std::size_t b = 0; b < skeleton_.bones.size(); ++b) {
      if (skeleton_.bones[b].dofs.empty() || seen_in_frame_[b] == index) continue;
      auto& ranges = missing_[b];
      if (!ranges.empty() && ranges.back().second == index - 1)
        ranges.back().second = index;
      else
        ranges.push_back({index, index});
    }
  }

  // A bone absent from every frame rests (some exporters never list the bones they do not
  // animate); one missing from some frames only is damaged data. Lenient, such a bone is
  // held and warned about; returns the bone missing from the earliest frame (-1: none).
  int check_missing_bones() {
    const int frames = motion_.frame_count();
    int worst_bone = -1;
    std::vector<std::vector<int>> groups;  // damaged bones with the same missing frames
    std::map<std::vector<std::pair<int, int>>, std::size_t> group_of;  // their index in groups
    for (std::size_t b = 0; b < skeleton_.bones.size(); ++b) {
      const auto& ranges = missing_[b];
      if (ranges.empty() || (ranges.size() == 1 && ranges[0] == std::pair{0, frames - 1})) continue;
      if (worst_bone < 0 || ranges[0].first < missing_[std::size_t(worst_bone)][0].first)
        worst_bone = int(b);
      if (!options_.lenient) continue;
      hold_missing(skeleton_.bones[b], ranges);
      const auto [group, added] = group_of.emplace(ranges, groups.size());
      if (added) groups.emplace_back();
      groups[group->second].push_back(int(b));
    }
    if (warnings_)
      for (const std::vector<int>& group : groups) warn_missing(group);
    return worst_bone;
  }

  // The bone's values in the frames it is missing from: its previous ones (its first, in
  // the frames before it appears), not zero.
  void hold_missing(const Bone& bone, const std::vector<std::pair<int, int>>& ranges) {
    const auto channels = std::size_t(bone.dofs.size());
    for (const auto& [first, last] : ranges) {
      const int from = first > 0 ? first - 1 : last + 1;
      const double* source = motion_.frame(from).data() + bone.channel_offset;
      for (int f = first; f <= last; ++f)
        std::copy(source, source + channels, motion_.frame(f).data() + bone.channel_offset);
    }
  }

  // One warning for a set of bones missing from the same frames (a file cut in its last
  // frame leaves many bones out of that frame), naming at most three bones.
  void warn_missing(const std::vector<int>& group) const {
    const auto& ranges = missing_[std::size_t(group[0])];
    std::string names;
    for (std::size_t i = 0; i < group.size() && i < 3; ++i) {
      if (i) names += i + 1 == group.size() ? " and " : ", ";
      names += quote(skeleton_.bones[std::size_t(group[i])].name);
    }
    if (group.size() > 3) names += " and " + std::to_string(group.size() - 3) + " more";
    const bool one = group.size() == 1;
    warnings_->push_back(path_ + ": " + (one ? "bone " : "bones ") + names +
                         (one ? " is" : " are") + " missing from frame" +
                         (ranges.size() > 1 || ranges[0].second > ranges[0].first ? "s " : " ") +
                         frame_ranges_text(ranges, motion_.first_frame) + ": held at " +
                         (one ? "its" : "their") + " previous values");
  }

  [[noreturn]] void fail_missing_bone(int bone_index) const {
    const int index = missing_[std::size_t(bone_index)][0].first;
    const std::string bone = quote(skeleton_.bones[std::size_t(bone_index)].name);
    const int line = frame_lines_[std::size_t(index)];
    if (index == motion_.frame_count() - 1)
      fail_at(path_, line,
              "the last frame, " + std::to_string(motion_.frame_number(index)) +
                  ", is cut short: bone " + bone + " is missing");
    fail_at(path_, line,
            "bone " + bone + " is missing from frame " +
                std::to_string(motion_.frame_number(index)) + ", though other frames give it");
  }

  const std::string& path_;
  const Skeleton& skeleton_;
  const MotionReadOptions& options_;
  std::vector<std::string>* warnings_;
  std::vector<BoneLayout> layouts_;
  std::unordered_map<std::string_view, int> bone_index_;  // bone name → skeleton index
  std::vector<char> is_angle_;  // which channels hold angles, to scale them as read
  double angle_scale_;
  int angle_keyword_line_ = 0;  // where :DEGREES or :RADIANS was, if anywhere
  bool in_frames_ = false;
  int frame_number_ = 0;
  std::vector<int> frame_lines_;    // each frame number's line
  std::vector<int> seen_in_frame_;  // per bone, the last frame index it appeared in
  // Per bone, the frames (index ranges) it is missing from, gathered as each frame closes.
  std::vector<std::vector<std::pair<int, int>>> missing_;
  int last_content_line_;
  Motion motion_;
};

}  // namespace

Motion parse_amc(std::string_view text, const std::string& path, const Skeleton& skeleton,
                 const MotionReadOptions& options, std::vector<std::string>* warnings) {
  check_file_kind(text, path, FileKind::amc);
  AmcReader reader(text, path, skeleton, options, warnings);
  for_each_line(text, path, [&](const Line& line) { reader.line(line); });
  return reader.finish();
}

Skeleton read_asf(const std::string& path) { return parse_asf(read_file(path), path); }

Motion read_amc(const std::string& path, const Skeleton& skeleton, const MotionReadOptions& options,
                std::vector<std::string>* warnings) {
  return parse_amc(read_file(path), path, skeleton, options, warnings);
}

}  // namespace kinema
