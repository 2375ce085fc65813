#include "kinema/mocap/timewarp.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <string>

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/line_reader.h"
#include "kinema/base/number_format.h"
#include "kinema/base/text.h"
#include "kinema/mocap/rotation.h"

namespace kinema {

namespace {

// Old frames this close to a whole number are that frame: a speed of 3 builds its knot from
// (N-1)/3, and the product back may miss 3·i by an ulp, which must not cost the bit-exact copy.
constexpr double whole_frame_tolerance = 1e-9;

double snap_to_whole(double frame) {
  const double whole = std::round(frame);
  return std::abs(frame - whole) <= whole_frame_tolerance ? whole : frame;
}

std::string format_number(double value) {
  std::string text;
  append_number(text, value);
  return text;
}

std::string format_pin(double old_frame, double new_frame) {
  return format_number(old_frame) + ":" + format_number(new_frame);
}

[[noreturn]] void fail(const std::string& message) { throw InputError(message); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// WarpCurve

WarpCurve::WarpCurve(std::vector<WarpKnot> knots, double new_frames_per_second)
    : knots_(std::move(knots)), new_frames_per_second_(new_frames_per_second) {
  if (!(std::isfinite(new_frames_per_second_) && new_frames_per_second_ > 0))
    fail("warp: frames per second must be a positive number, got " +
         format_number(new_frames_per_second_));
  if (knots_.empty() || knots_[0].new_frame != 0.0 || knots_[0].old_frame != 0.0)
    fail("warp: the curve must start at frame (0, 0)");
  for (std::size_t k = 1; k < knots_.size(); ++k) {
    const WarpKnot& a = knots_[k - 1];
    const WarpKnot& b = knots_[k];
    if (!std::isfinite(b.new_frame) || !std::isfinite(b.old_frame))
      fail("warp: knot frames must be finite numbers");
    if (!(b.new_frame > a.new_frame && b.old_frame > a.old_frame))
      fail("warp: knots must increase in both coordinates");
  }
  const double count = std::floor(knots_.back().new_frame + whole_frame_tolerance) + 1;
  if (count > max_warped_frames)
    fail("warp: the warped motion would have " + format_number(count) + " frames, more than " +
         std::to_string(max_warped_frames));
  new_frame_count_ = int(count);
}

namespace {

// The curve through `knots` read from coordinate `from` to coordinate `to` (both increase
// along the knots, so either way is a monotone piecewise-linear function), clamped at the ends.
double follow_knots(std::span<const WarpKnot> knots, double x, double WarpKnot::*from,
                    double WarpKnot::*to) {
  if (!(x > knots.front().*from)) return knots.front().*to;
  if (x >= knots.back().*from) return knots.back().*to;
  // The first knot strictly after x; its predecessor is at or before it.
  const auto after = std::upper_bound(knots.begin(), knots.end(), x,
                                      [from](double v, const WarpKnot& k) { return v < k.*from; });
  const WarpKnot& a = *(after - 1);
  const WarpKnot& b = *after;
  if (x == a.*from) return a.*to;
  const double slope = (b.*to - a.*to) / (b.*from - a.*from);
  return snap_to_whole(a.*to + (x - a.*from) * slope);
}

}  // namespace

double WarpCurve::old_frame_at(double new_frame) const {
  return follow_knots(knots_, new_frame, &WarpKnot::new_frame, &WarpKnot::old_frame);
}

double WarpCurve::new_frame_at(double old_frame) const {
  return follow_knots(knots_, old_frame, &WarpKnot::old_frame, &WarpKnot::new_frame);
}

std::vector<double> WarpCurve::old_frames() const {
  std::vector<double> frames(static_cast<std::size_t>(new_frame_count_));
  for (int i = 0; i < new_frame_count_; ++i) frames[std::size_t(i)] = old_frame_at(i);
  return frames;
}

// ---------------------------------------------------------------------------------------------
// Builders

std::vector<WarpPin> parse_warp_pins(std::string_view text) {
  auto bad = [&](std::string_view what) -> std::vector<WarpPin> {
    fail("warp map: expected OLD:NEW[,OLD:NEW...] (e.g. 328:300), got " + quote(what));
  };
  auto parse_frame = [&](std::string_view s, double& value) {
    return parse_number(trim_blanks(s), value) && std::isfinite(value);
  };

  std::vector<WarpPin> pins;
  std::string_view rest = text;
  if (trim_blanks(rest).empty()) return bad(text);
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    const std::size_t colon = item.find(':');
    WarpPin pin;
    if (colon == std::string_view::npos || !parse_frame(item.substr(0, colon), pin.old_frame) ||
        !parse_frame(item.substr(colon + 1), pin.new_frame))
      return bad(trim_blanks(item).empty() ? text : trim_blanks(item));
    pins.push_back(pin);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return pins;
}

WarpCurve map_warp(const Motion& motion, std::span<const WarpPin> pins) {
  const int first = motion.first_frame;
  const double last_old = motion.frame_count() - 1;
  std::vector<WarpKnot> knots{{0.0, 0.0, false}};
  for (const WarpPin& pin : pins) {
    const double old_index = pin.old_frame - first;
    const double new_index = pin.new_frame - first;
    const std::string pin_text = format_pin(pin.old_frame, pin.new_frame);
    if (!std::isfinite(old_index) || !std::isfinite(new_index))
      fail("warp map: pin " + pin_text + " is not a pair of numbers");
    if (knots.size() == 1 && old_index == 0.0 && new_index == 0.0) {
      knots[0].pinned = true;  // the first frame on itself: allowed, changes nothing
      continue;
    }
    if (old_index == 0.0 && new_index != 0.0)
      fail("warp map: pin " + pin_text + " would move the first frame " + std::to_string(first) +
           ", which stays where it is");
    if (old_index > last_old)
      fail("warp map: pin " + pin_text + " names old frame " + format_number(pin.old_frame) +
           ", after the motion's last frame " + std::to_string(first + int(last_old)));
    const WarpKnot& previous = knots.back();
    if (!(old_index > previous.old_frame && new_index > previous.new_frame)) {
      const std::string previous_text =
          format_pin(previous.old_frame + first, previous.new_frame + first);
      fail("warp map: pins must increase in both columns, but " + pin_text + " follows " +
           previous_text + (knots.size() == 1 ? " (the first frame)" : ""));
    }
    knots.push_back({new_index, old_index, true});
  }
  // After the last pin the motion plays on at its own speed.
  const WarpKnot last = knots.back();
  if (last.old_frame < last_old)
    knots.push_back({last.new_frame + (last_old - last.old_frame), last_old, false});
  return WarpCurve(std::move(knots), motion.frames_per_second);
}

namespace {

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  while (true) {
    const std::size_t at = line.find_first_of(",;\t");
    fields.push_back(trim_blanks(line.substr(0, at)));
    if (at == std::string_view::npos) return fields;
    line.remove_prefix(at + 1);
  }
}

bool names_old_column(std::string_view name) {
  const std::string lower = lowercase(name);
  return lower.find("motion") != std::string::npos || lower.find("old") != std::string::npos;
}

}  // namespace

std::vector<WarpPin> parse_warp_map_file(std::string_view text, const std::string& path,
                                         int motion_first_frame) {
  const auto bad = [&](int line, const std::string& message) -> void {
    fail_at(path, line, message, "map_file");
  };
  std::optional<double> new_first;  // the first column's first frame number
  bool swapped = false, data = false, header_allowed = true;
  std::vector<WarpPin> pins;
  for (LineReader lines(text); lines.next();) {
    const std::string_view line = trim_blanks(lines.line());
    const int line_number = lines.number();
    if (line.empty()) continue;
    if (line.front() == '#') {
      constexpr std::string_view key = "reference first frame:";
      const std::size_t at = line.find(key);
      double first = 0;
      if (at != std::string_view::npos && !data) {
        if (!parse_number(trim_blanks(line.substr(at + key.size())), first))
          bad(line_number, "expected a frame number after 'reference first frame:'");
        new_first = first;
      }
      continue;
    }
    const std::vector<std::string_view> fields = split_fields(line);
    double a = 0, b = 0;
    const bool numbers = fields.size() == 2 && parse_number(fields[0], a) &&
                         parse_number(fields[1], b) && std::isfinite(a) && std::isfinite(b);
    if (!numbers && header_allowed && fields.size() == 2) {
      swapped = names_old_column(fields[0]) && !names_old_column(fields[1]);
      header_allowed = false;
      continue;
    }
    if (!numbers)
      bad(line_number,
          "expected two frame numbers NEW,OLD (the reference's frame, then the "
          "motion's), got " +
              quote(line));
    header_allowed = false;
    data = true;
    if (swapped) std::swap(a, b);
    pins.push_back({b, a - new_first.value_or(motion_first_frame) + motion_first_frame});
  }
  if (pins.empty()) bad(0, "no frame pairs in the map file");
  return pins;
}

WarpCurve speed_warp(const Motion& motion, double speed) {
  if (!(std::isfinite(speed) && speed > 0))
    fail("warp: speed must be a positive number, got " + format_number(speed));
  const double last_old = motion.frame_count() - 1;
  std::vector<WarpKnot> knots{{0.0, 0.0, false}};
  if (last_old > 0) knots.push_back({last_old / speed, last_old, false});
  return WarpCurve(std::move(knots), motion.frames_per_second);
}

WarpCurve fps_warp(const Motion& motion, double new_frames_per_second) {
  if (!(std::isfinite(new_frames_per_second) && new_frames_per_second > 0))
    fail("warp: frames per second must be a positive number, got " +
         format_number(new_frames_per_second));
  if (!(std::isfinite(motion.frames_per_second) && motion.frames_per_second > 0))
    fail("warp: the motion's frames per second must be a positive number, got " +
         format_number(motion.frames_per_second));
  const double last_old = motion.frame_count() - 1;
  std::vector<WarpKnot> knots{{0.0, 0.0, false}};
  if (last_old > 0)
    knots.push_back({last_old * new_frames_per_second / motion.frames_per_second, last_old, false});
  return WarpCurve(std::move(knots), new_frames_per_second);
}

// ---------------------------------------------------------------------------------------------
// Sampling

MotionSampler::MotionSampler(const Skeleton& skeleton) : channel_count_(skeleton.channel_count) {
  for (const Bone& bone : skeleton.bones) {
    const BoneChannels& kind = bone.channels;
    for (std::size_t d = 0; d < bone.dofs.size(); ++d)
      if (!is_rotation(bone.dofs[d])) linear_.push_back(bone.channel_offset + int(d));
    const auto& axes = kind.rotation_axes;
    const bool tait_bryan =
        kind.rotation_count == 3 && axes[0] != axes[1] && axes[1] != axes[2] && axes[0] != axes[2];
    if (tait_bryan) {
      Slerped s{};
      for (int n = 0; n < 3; ++n) s.channels[n] = bone.channel_offset + kind.rotation[n];
      s.axes = axes;
      slerped_.push_back(s);
    } else {
      // One or two rotations (or a degenerate repeated axis): linear in the angles.
      for (int n = 0; n < kind.rotation_count; ++n)
        linear_.push_back(bone.channel_offset + kind.rotation[n]);
    }
  }
}

void MotionSampler::sample(const Motion& motion, double old_frame, std::span<const double> near,
                           std::span<double> out) const {
  const std::size_t frame = std::size_t(channel_count_);
  if (motion.channel_count != channel_count_ || out.size() != frame ||
      (!near.empty() && near.size() != frame))
    throw std::invalid_argument(
        "sample_motion: the skeleton has " + std::to_string(channel_count_) +
        " channels, but was given a motion of " + std::to_string(motion.channel_count) +
        ", an output of " + std::to_string(out.size()) + " and a near frame of " +
        std::to_string(near.size()));
  if (motion.frame_count() == 0) throw std::invalid_argument("sample_motion: the motion is empty");
  const int last = motion.frame_count() - 1;
  const double t = std::clamp(snap_to_whole(old_frame), 0.0, double(std::max(last, 0)));
  const int below = int(std::floor(t));
  const double u = t - below;
  const std::span<const double> a = motion.frame(below);
  if (u == 0.0 || below >= last) {
    std::copy(a.begin(), a.end(), out.begin());  // a whole frame: bit for bit
    return;
  }
  const std::span<const double> b = motion.frame(below + 1);
  const std::span<const double> reference = near.empty() ? a : near;

  for (int c : linear_) out[c] = a[c] + u * (b[c] - a[c]);
  for (const Slerped& bone : slerped_) {
    std::array<double, 3> angles_a{}, angles_b{}, near_angles{};
    for (int n = 0; n < 3; ++n) {
      angles_a[n] = a[bone.channels[n]];
      angles_b[n] = b[bone.channels[n]];
      near_angles[n] = reference[bone.channels[n]];
    }
    const Eigen::Quaterniond qa = euler_to_quaternion(angles_a, bone.axes);
    const Eigen::Quaterniond qb = euler_to_quaternion(angles_b, bone.axes);
    const Eigen::Matrix3d rotation = slerp_short(qa, qb, u).normalized().toRotationMatrix();
    const std::array<double, 3> angles = matrix_to_euler(rotation, bone.axes, near_angles);
    for (int n = 0; n < 3; ++n) out[bone.channels[n]] = angles[n];
  }
}

void sample_motion(const Skeleton& skeleton, const Motion& motion, double old_frame,
                   std::span<const double> near, std::span<double> out) {
  MotionSampler(skeleton).sample(motion, old_frame, near, out);
}

Motion warp_motion(const Skeleton& skeleton, const Motion& motion, const WarpCurve& curve) {
  Motion warped;
  warped.first_frame = motion.first_frame;
  warped.frames_per_second = curve.new_frames_per_second();
  warped.channel_count = motion.channel_count;
  if (motion.frame_count() == 0) return warped;
  const int count = curve.new_frame_count();
  warped.channels.resize(std::size_t(count) * std::size_t(motion.channel_count));
  const MotionSampler sampler(skeleton);
  for (int i = 0; i < count; ++i) {
    const std::span<const double> previous =
        i > 0 ? std::span<const double>(warped.frame(i - 1)) : std::span<const double>();
    sampler.sample(motion, curve.old_frame_at(i), previous, warped.frame(i));
  }
  return warped;
}

WarpCurve make_warp_curve(const Motion& motion, const WarpRequest& request) {
  switch (request.kind) {
    case WarpRequest::Kind::map:
      return map_warp(motion, parse_warp_pins(request.map));
    case WarpRequest::Kind::map_file: {
      const std::vector<WarpPin> pins = parse_warp_map_file(
          read_file(request.map_file), display_path(request.map_file), motion.first_frame);
      try {
        const WarpCurve curve = map_warp(motion, pins);
        std::vector<WarpKnot> knots(curve.knots().begin(), curve.knots().end());
        for (WarpKnot& knot : knots) knot.pinned = false;
        return WarpCurve(std::move(knots), curve.new_frames_per_second());
      } catch (const InputError& e) {
        // map_warp speaks of pins; here they are the file's rows.
        fail_at(display_path(request.map_file), 0, e.what(), "map_file");
      }
    }
    case WarpRequest::Kind::speed:
      return speed_warp(motion, request.speed);
    case WarpRequest::Kind::fps:
      return fps_warp(motion, request.fps);
    case WarpRequest::Kind::none:
      break;
  }
  throw std::logic_error("make_warp_curve: no warp requested");
}

}  // namespace kinema
