// Reading BVH. The hierarchy is read token by token (a joint's braces and keywords may sit
// on one line or several; a keyword's values are on its line), the motion line by line (a
// frame is one line). Lines and tokens are taken from the text as they are read, never
// listed, so memory is the text's bytes and the motion's values, whatever the text holds.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <numbers>

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/file_kind.h"
#include "kinema/base/line_reader.h"
#include "kinema/base/text.h"
#include "kinema/mocap/bvh/bvh.h"
#include "kinema/mocap/skeleton_builder.h"

namespace kinema {
namespace {

constexpr double deg_to_rad = std::numbers::pi / 180.0;

// As the ASF/AMC reader's limits (acclaim_read.cpp): values beyond bvh_max_magnitude are
// not measurements, and a motion holds at most 2^27 values (1 GiB).
constexpr double max_magnitude = bvh_max_magnitude;
constexpr std::size_t max_motion_values = std::size_t(1) << 27;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Joint names longer than this are refused: no exporter writes more than a few dozen bytes,
// and every name is repeated on each row of `kinema positions` (a 100 MB name made a 200 MB
// CSV of a 118 KB file). End Sites' made-up names add their suffix to it.
constexpr std::size_t max_name_bytes = 256;

// The first token of `line`, which loses it and the white space before; "" at its end.
std::string_view take_token(std::string_view& line) {
  std::size_t i = 0;
  while (i < line.size() && is_space(line[i])) ++i;
  std::size_t j = i;
  while (j < line.size() && !is_space(line[j])) ++j;
  const std::string_view token = line.substr(i, j - i);
  line.remove_prefix(j);
  return token;
}

// What ends a keyword's values: a brace or the next keyword, so that a hierarchy may be
// written with several keywords on one line (`End Site { OFFSET 0 5 0 }`).
bool ends_values(std::string_view token) {
  static constexpr std::string_view words[] = {"{",   "}",        "ROOT",   "JOINT",
                                               "End", "CHANNELS", "OFFSET", "MOTION"};
  return std::find(std::begin(words), std::end(words), token) != std::end(words);
}

// How many tokens `line` holds, counted up to `limit` + 1 at most (nothing is stored, so a
// line of 50 million tokens costs no memory; `limit` + 1 says "more than limit").
std::size_t count_tokens(std::string_view line, std::size_t limit) {
  std::size_t count = 0;
  while (count <= limit && !take_token(line).empty()) ++count;
  return count;
}

// The first of a row's first `limit` tokens that is not a number; empty when there is none.
std::string_view first_non_number(std::string_view row, std::size_t limit) {
  double value = 0;
  std::string_view t = take_token(row);
  for (std::size_t k = 0; k < limit && !t.empty(); ++k, t = take_token(row))
    if (!parse_number(t, value)) return t;
  return {};
}

bool parse_channel(std::string_view token, Dof& dof) {
  static constexpr std::string_view names[] = {"Xrotation", "Yrotation", "Zrotation",
                                               "Xposition", "Yposition", "Zposition"};
  for (int i = 0; i < 6; ++i)
    if (equal_ignoring_case(token, names[i])) {
      dof = Dof(i);
      return true;
    }
  return false;
}

// Reads every joint's position channels as displacements from its OFFSET, by `rule`
// (bvh.h): a replacing joint's values become value − OFFSET on their axes, in every frame.
BvhTranslationCount apply_translation_rule(const Skeleton& skeleton, Motion& motion,
                                           BvhTranslation rule) {
  BvhTranslationCount count;
  for (const Bone& bone : skeleton.bones) {
    const std::array<int, 3>& columns = bone.channels.translation;
    if (columns == std::array<int, 3>{-1, -1, -1}) continue;
    const bool replace = rule == BvhTranslation::replace ||
                         (rule == BvhTranslation::automatic && motion.frame_count() > 0 &&
                          translation_replaces_offset(bone, motion.frame(0)));
    ++(replace ? count.replaced : count.added);
    if (!replace) continue;
    for (int f = 0; f < motion.frame_count(); ++f) {
      double* channels = motion.frame(f).data() + bone.channel_offset;
      for (int a = 0; a < 3; ++a)
        if (columns[std::size_t(a)] >= 0) channels[columns[std::size_t(a)]] -= bone.offset[a];
    }
  }
  return count;
}

class BvhReader {
 public:
  BvhReader(std::string_view text, const std::string& path, const MotionReadOptions& options,
            std::vector<std::string>* warnings)
      : path_(path), options_(options), warnings_(warnings), lines_(text) {
    document_.path = path;
    document_.angles_in_degrees = true;
  }

  Clip read() {
    hierarchy();
    name_end_sites(document_, end_sites_);
    Clip clip;
    clip.skeleton = build_skeleton(std::move(document_));
    clip.motion = motion(clip.skeleton);
    clip.bvh_translation =
        apply_translation_rule(clip.skeleton, clip.motion, options_.bvh_translation);
    return clip;
  }

 private:
  [[noreturn]] void fail(int line, const std::string& message) const {
    fail_at(path_, line, message);
  }

  // Moves to the next line holding a token; false at the end of the text.
  bool next_line() {
    while (lines_.next()) {
      line_ = lines_.line();
      if (has_token()) return true;
    }
    line_ = {};
    at_end_ = true;
    return false;
  }
  // The current line's number; past the end, the number after the last line.
  int line_number() const { return lines_.number() + (at_end_ ? 1 : 0); }
  int line_count() const { return lines_.number(); }  // once at the end
  bool has_token() const {
    return std::any_of(line_.begin(), line_.end(), [](char c) { return !is_space(c); });
  }
  // The next token, on this line or a later one; "" at the end of the text.
  std::string_view next_token() {
    if (!has_token() && !next_line()) return {};
    return take_token(line_);
  }
  // The next token on this line, left there; "" at the line's end.
  std::string_view peek_token() const {
    std::string_view rest = line_;
    return take_token(rest);
  }
  // The values the current keyword has on its line: its tokens up to the line's end, a
  // brace or the next keyword, counted up to `limit` + 1.
  std::size_t values_on_line(std::size_t limit) const {
    std::string_view rest = line_;
    std::size_t count = 0;
    for (std::string_view t = take_token(rest); count <= limit && !t.empty() && !ends_values(t);
         t = take_token(rest))
      ++count;
    return count;
  }
  // The current line's tokens into `out`, at most `limit` of them; returns how many the
  // line holds, up to `limit` + 1 ("more than limit").
  std::size_t take_line(std::string_view* out, std::size_t limit) {
    std::size_t count = 0;
    for (std::string_view t = take_token(line_); !t.empty() && count <= limit;
         t = take_token(line_))
      if (count++ < limit) out[count - 1] = t;
    return count;
  }

  double number(std::string_view token, int line) const {
    double value = 0;
    if (!parse_number(token, value)) fail(line, quote(token) + " is not a number");
    if (!std::isfinite(value)) fail(line, quote(token) + " is not a finite number");
    if (std::abs(value) > max_magnitude)
      fail(line, quote(token) + " is out of range: values are at most 1e12 either side of 0");
    return value;
  }

  // What an open brace belongs to.
  struct Open {
    int bone;  // document index
    bool end_site;
    bool has_offset;
    bool has_channels;
    int line;
  };

  void hierarchy() {
    if (!next_line() || !equal_ignoring_case(next_token(), "HIERARCHY"))
      fail(line_count() == 0 ? 0 : line_number(), "a BVH file starts with HIERARCHY");
    std::vector<Open> open;
    while (true) {
      const std::string_view key = next_token();
      const int line = line_number();
      if (key.empty()) {
        if (!open.empty())
          fail(open.back().line,
               "unbalanced braces: " +
                   quote(document_.bones[std::size_t(open.back().bone)].bone.name) +
                   " is not closed");
        fail(line_count(), "missing MOTION section");
      }
      if (key == "MOTION") {
        if (!open.empty())
          fail(line, "MOTION inside " +
                         quote(document_.bones[std::size_t(open.back().bone)].bone.name) +
                         " (unbalanced braces: a '}' is missing)");
        if (document_.bones.empty()) fail(line, "no ROOT in the hierarchy");
        return;
      }
      if (key == "ROOT" || key == "JOINT" || key == "End") {
        const bool end_site = key == "End";
        if (key == "ROOT" && !open.empty()) fail(line, "ROOT inside a joint");
        if (key != "ROOT" && open.empty())
          fail(line, quote(key) + " outside any ROOT (unbalanced braces?)");
        if (!open.empty() && open.back().end_site) fail(line, quote(key) + " inside an End Site");
        open.push_back(begin_bone(key, end_site, open.empty() ? -1 : open.back().bone, line));
        continue;
      }
      if (open.empty()) {
        if (key == "}") fail(line, "unbalanced braces: '}' without '{'");
        fail(line, "expected ROOT or MOTION, found " + quote(key));
      }
      Open& bone = open.back();
      Bone& b = document_.bones[std::size_t(bone.bone)].bone;
      if (key == "OFFSET") {
        if (bone.has_offset) fail(line, "second OFFSET in " + quote(b.name));
        const std::size_t values = values_on_line(3);
        if (values < 3) fail(line, "too few values for OFFSET: expected 3");
        if (values > 3) fail(line, "too many values for OFFSET: expected 3");
        for (int a = 0; a < 3; ++a) b.offset[a] = number(next_token(), line);
        bone.has_offset = true;
      } else if (key == "CHANNELS") {
        if (bone.end_site) fail(line, "CHANNELS in an End Site");
        if (bone.has_channels) fail(line, "second CHANNELS in " + quote(b.name));
        channels(b, line);
        bone.has_channels = true;
      } else if (key == "}") {
        if (!bone.has_offset) fail(bone.line, quote(b.name) + " has no OFFSET");
        open.pop_back();
      } else if (key == "{") {
        fail(line, "unbalanced braces: a second '{' in " + quote(b.name));
      } else {
        fail(line, "unknown keyword " + quote(key) + " in " + quote(b.name));
      }
    }
  }

  Open begin_bone(std::string_view key, bool end_site, int parent, int line) {
    DocumentBone bone;
    bone.line = line;
    bone.root = parent < 0;
    bone.bone.rotations_about_own_axes = true;
    if (end_site) {
      const std::string_view site = next_token();
      if (site != "Site") fail(line, "expected 'End Site', found 'End " + std::string(site) + "'");
      bone.bone.name = document_.bones[std::size_t(parent)].bone.name + "_end";
    } else {
      // The name is the rest of the line: a few exporters write names with spaces.
      std::string name;
      for (std::string_view word = peek_token(); !word.empty() && word != "{";
           word = peek_token()) {
        if (!name.empty()) name += ' ';
        name += take_token(line_);
        if (name.size() > max_name_bytes)
          fail(line, "the joint name " + quote(name) + " is longer than " +
                         std::to_string(max_name_bytes) + " bytes");
      }
      if (name.empty()) fail(line, std::string(key) + " without a name");
      bone.bone.name = std::move(name);
    }
    if (next_token() != "{") fail(line, "expected '{' after " + quote(bone.bone.name));
    if (document_.bones.size() >= std::size_t(max_skeleton_bones))
      fail(line, "more than " + std::to_string(max_skeleton_bones) + " joints");
    const int index = int(document_.bones.size());
    if (parent >= 0) document_.links.push_back({parent, index, line});
    if (end_site) end_sites_.push_back({parent, index, line});
    document_.bones.push_back(std::move(bone));
    return {index, end_site, false, false, line};
  }

  void channels(Bone& bone, int line) {
    const std::string_view count_token = next_token();
    int count = 0;
    if (!parse_number(count_token, count) || count < 0 || count > 6)
      fail(line, "CHANNELS needs a count from 0 to 6, not " + quote(count_token));
    if (const std::size_t listed = values_on_line(6); listed != std::size_t(count))
      fail(line, "CHANNELS " + std::to_string(count) + " lists " +
                     (listed > 6 ? "more than 6" : std::to_string(listed)) + " channels");
    for (int c = 0; c < count; ++c) {
      const std::string_view name = next_token();
      Dof dof;
      if (!parse_channel(name, dof)) fail(line, "unknown channel " + quote(name));
      if (std::find(bone.dofs.begin(), bone.dofs.end(), dof) != bone.dofs.end())
        fail(line, "channel " + quote(name) + " given twice");
      bone.dofs.push_back(dof);
    }
  }

  // The line after the hierarchy's MOTION: `Frames: N`, `Frame Time: T`, then N rows.
  Motion motion(const Skeleton& skeleton) {
    Motion motion;
    motion.first_frame = 0;
    motion.channel_count = skeleton.channel_count;
    if (has_token()) fail(line_number(), "MOTION stands alone on its line");
    const long long frames = frame_count(skeleton);
    const int frames_line = line_number();
    motion.frames_per_second = frame_rate();
    frame_rows(skeleton, frames, frames_line, motion);
    return motion;
  }

  // `Frames: N`, N checked against what a motion may hold.
  long long frame_count(const Skeleton& skeleton) {
    if (!next_line()) fail(line_number(), "missing 'Frames:' after MOTION");
    const int frames_line = line_number();
    long long frames = 0;
    std::string_view words[2];
    if (take_line(words, 2) != 2 || !equal_ignoring_case(words[0], "Frames:"))
      fail(frames_line, "expected 'Frames: N' after MOTION");
    if (!parse_number(words[1], frames) || frames < 0)
      fail(frames_line, quote(words[1]) + " is not a frame count");
    if (frames == 0) fail(frames_line, "no frames in motion");
    if (skeleton.channel_count == 0) fail(frames_line, "no CHANNELS in the hierarchy");
    if (std::size_t(frames) > max_motion_values / std::size_t(skeleton.channel_count))
      fail(frames_line, "the motion is too long: more than " +
                            std::to_string(max_motion_values / skeleton.channel_count) +
                            " frames of " + std::to_string(skeleton.channel_count) + " channels");
    return frames;
  }

  // `Frame Time: T` as frames per second, a near-whole rate made whole.
  double frame_rate() {
    if (!next_line()) fail(line_number(), "missing 'Frame Time:' after 'Frames:'");
    std::string_view words[3];
    if (take_line(words, 3) != 3 || !equal_ignoring_case(words[0], "Frame") ||
        !equal_ignoring_case(words[1], "Time:"))
      fail(line_number(), "expected 'Frame Time: SECONDS' after 'Frames:'");
    double frame_time = 0;
    if (!parse_number(words[2], frame_time) || !std::isfinite(frame_time) || !(frame_time > 0))
      fail(line_number(), quote(words[2]) + " is not a frame time in seconds");
    double rate = 1.0 / frame_time;
    // `.0083333` means 120: a rate within 0.01% of a whole number is that number.
    const double whole = std::round(rate);
    if (std::abs(rate - whole) <= 1e-4 * whole) rate = whole;
    // The rates --fps-in takes (motion.h): a Frame Time of 1e300 s is no more a capture than
    // --fps-in 1e-300, and would make a video of the motion last for ever.
    if (!Motion::valid_frames_per_second(rate)) {
      std::string message = quote(words[2]) + " is not a frame time in seconds giving ";
      append_number(message, Motion::min_frames_per_second);
      message += " to ";
      append_number(message, Motion::max_frames_per_second);
      fail(line_number(), message + " frames per second");
    }
    return rate;
  }

  // The `frames` rows of values after `Frame Time:` into `motion`, angles in radians.
  void frame_rows(const Skeleton& skeleton, long long frames, int frames_line, Motion& motion) {
    std::vector<char> is_angle(std::size_t(skeleton.channel_count), 0);
    for (const Bone& bone : skeleton.bones)
      for (std::size_t d = 0; d < bone.dofs.size(); ++d)
        is_angle[std::size_t(bone.channel_offset) + d] = is_rotation(bone.dofs[d]);

    // Grown row by row: a `Frames:` line is not a reason to allocate more than the text
    // can hold (a value takes at least two bytes).
    motion.channels.reserve(std::min(std::size_t(frames) * std::size_t(skeleton.channel_count),
                                     lines_.text().size() / 2 + 1));
    long long row = 0;
    while (next_line()) {
      const int line = line_number();
      if (row == frames)
        fail(line, "more frame rows than the " + std::to_string(frames) +
                       " 'Frames:' gives (line " + std::to_string(frames_line) + ")");
      // Counted up to one more than a row holds: a row of 50 million tokens is refused
      // at its first token too many, and nothing of it is kept.
      const std::size_t channels = std::size_t(skeleton.channel_count);
      const std::size_t values = count_tokens(line_, channels);
      if (values != channels) {
        const std::string why = what_is_wrong_with_row(row, values, channels);
        // A file cut in its last row (a copy or a capture stopped early) loses that row.
        if (options_.lenient && values < channels && !next_line()) {
          warn(line, "the last frame row, cut short, is left out (" + why + ")");
          break;
        }
        fail(line, why);
      }
      motion.channels.resize(motion.channels.size() + channels);
      double* out = motion.channels.data() + std::size_t(row) * channels;
      for (std::size_t v = 0; v < channels; ++v) {
        const double value = number(take_token(line_), line);
        out[v] = is_angle[v] ? value * deg_to_rad : value;
      }
      ++row;
    }
    if (row != frames) too_few_rows(frames, row, frames_line);
  }

  // Of the current row, which holds `values` of `channels` values.
  std::string what_is_wrong_with_row(long long row, std::size_t values,
                                     std::size_t channels) const {
    // A value that is no number says more than a count: "-" is what a row cut inside its
    // last number ends with.
    const std::string_view bad = first_non_number(line_, channels + 1);
    if (!bad.empty()) return quote(bad) + " is not a number in frame " + std::to_string(row);
    return std::string(values < channels ? "too few" : "too many") + " values in frame " +
           std::to_string(row) + ": expected " + std::to_string(channels) + ", found " +
           (values < channels ? std::to_string(values) : "more");
  }

  // Fewer rows than `Frames:` gives: an error, or (lenient, with one row at least) a warning.
  void too_few_rows(long long frames, long long rows, int frames_line) const {
    const std::string given = "'Frames: " + std::to_string(frames) + "' but " +
                              std::to_string(rows) + " frame row" +
                              (rows == 1 ? " follows" : "s follow");
    if (!options_.lenient || rows == 0) fail(frames_line, given);
    const std::string missing = rows + 1 == frames ? "frame " + std::to_string(rows) + " is"
                                                   : "frames " + std::to_string(rows) + "-" +
                                                         std::to_string(frames - 1) + " are";
    warn(frames_line,
         given + ": " + missing + " missing, the motion ends at frame " + std::to_string(rows - 1));
  }

  // A warning at `line` (0: none), when they are collected.
  void warn(int line, const std::string& message) const {
    if (warnings_)
      warnings_->push_back(path_ + (line > 0 ? ":" + std::to_string(line) : "") + ": " + message);
  }

  const std::string& path_;
  const MotionReadOptions& options_;
  std::vector<std::string>* warnings_;
  LineReader lines_;
  bool at_end_ = false;    // past the last line
  std::string_view line_;  // what is left of the current line
  SkeletonDocument document_;
  std::vector<DocumentLink> end_sites_;  // named once every joint's name is known
};

}  // namespace

const char* bvh_translation_name(BvhTranslation rule) {
  switch (rule) {
    case BvhTranslation::add:
      return "add";
    case BvhTranslation::replace:
      return "replace";
    case BvhTranslation::automatic:
      break;
  }
  return "auto";
}

std::optional<BvhTranslation> bvh_translation_from_name(std::string_view name) {
  for (BvhTranslation rule :
       {BvhTranslation::add, BvhTranslation::replace, BvhTranslation::automatic})
    if (name == bvh_translation_name(rule)) return rule;
  return std::nullopt;
}

bool translation_replaces_offset(const Bone& bone, std::span<const double> frame) {
  double to_offset = 0, to_zero = 0;  // squared, over the axes that tell
  bool told = false;
  for (int a = 0; a < 3; ++a) {
    const int column = bone.channels.translation[std::size_t(a)];
    if (column < 0 || bone.offset[a] == 0) continue;
    const double value = frame[std::size_t(bone.channel_offset + column)];
    to_offset += (value - bone.offset[a]) * (value - bone.offset[a]);
    to_zero += value * value;
    told = true;
  }
  return told && to_offset <= to_zero / 4;
}

Clip parse_bvh(std::string_view text, const std::string& path, const MotionReadOptions& options,
               std::vector<std::string>* warnings) {
  check_file_kind(text, path, FileKind::bvh);
  return BvhReader(text, path, options, warnings).read();
}

Clip read_bvh(const std::string& path, const MotionReadOptions& options,
              std::vector<std::string>* warnings) {
  return parse_bvh(read_file(path), path, options, warnings);
}

bool is_bvh(const std::string& path, std::string_view text) {
  if (path.size() >= 4 &&
      equal_ignoring_case(std::string_view(path).substr(path.size() - 4), ".bvh"))
    return true;
  return sniff_file_kind(text) == FileKind::bvh;
}

}  // namespace kinema
