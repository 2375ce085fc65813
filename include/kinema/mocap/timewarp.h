// Time warping: retiming a motion through a warp curve, and sampling a motion between frames.
//
// A warp curve maps each frame of the new (warped) motion to a fractional frame of the old
// one. It works in frame *indices* (0 = a motion's first row), not AMC numbers; the builders
// below take AMC numbers (what the user types) and convert with Motion::first_frame. The new
// motion keeps the old first_frame, so an index i is the AMC number first_frame + i in both.
//
// Sampling the old motion at a fractional index t = i + u (0 < u < 1) per bone:
//   - translations (tx ty tz, the root's TX TY TZ) and lengths (l): linear;
//   - the root and every bone with three rotational DOFs: each neighbour's rotation is built
//     from its Euler angles in the bone's own DOF order (rotation.h, as forward kinematics
//     does), the unit quaternions are slerped on the shorter arc, and the result goes back to
//     Euler angles in the same order, picking the equivalent triple closest to the previous
//     output frame (so curves stay continuous: no 360° jumps, no family flips);
//   - bones with one or two rotational DOFs: linear in the angles (for one DOF this is the
//     slerp about that axis; for two it keeps the result representable in the bone's DOFs).
// At a whole index the old frame is copied bit for bit.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/mocap/motion.h"
#include "kinema/mocap/skeleton.h"

namespace kinema {

// One corner of a piecewise-linear warp curve, in frame indices.
struct WarpKnot {
  double new_frame = 0.0;  // index into the warped motion
  double old_frame = 0.0;  // index into the original motion
  bool pinned = false;     // a user's pin (--map), to be marked on plots; false if implied
};

// A monotone piecewise-linear curve: old frame index as a function of new frame index.
// The knots increase strictly in both coordinates; the first is (0, 0) and the last reaches
// the old motion's last frame, so the curve covers the old motion exactly once. Smooth
// curves (or curves fitted by aligning two motions) can later interpolate the same knots
// differently; callers should only rely on old_frame_at(), knots() and the counts.
class WarpCurve {
 public:
  // The longest warped motion accepted: over two hours at 120 frames per second. Longer is
  // far more likely a slip (--speed 1e-6) than a wish, and would not fit in memory.
  static constexpr int max_warped_frames = 1'000'000;

  // Throws InputError unless the knots increase strictly in both coordinates, the first is
  // (0, 0), every value is finite, new_frames_per_second > 0, and the curve gives at most
  // max_warped_frames frames.
  WarpCurve(std::vector<WarpKnot> knots, double new_frames_per_second);

  // The old (fractional) frame index that new frame index `new_frame` shows. Linear between
  // knots; clamped to the curve's range outside it.
  double old_frame_at(double new_frame) const;
  // The inverse: the new (fractional) frame index at which old frame `old_frame` is shown.
  double new_frame_at(double old_frame) const;

  // Frames of the warped motion: every whole new index up to the last knot.
  int new_frame_count() const { return new_frame_count_; }
  // Frames per second of the warped motion (differs from the old one only for fps_warp).
  double new_frames_per_second() const { return new_frames_per_second_; }

  std::span<const WarpKnot> knots() const { return knots_; }

  // old_frame_at(i) for every new frame i, e.g. to plot the curve.
  std::vector<double> old_frames() const;

 private:
  std::vector<WarpKnot> knots_;
  double new_frames_per_second_;
  int new_frame_count_;
};

// A user's pin: old frame OLD lands on new frame NEW, both AMC frame numbers.
struct WarpPin {
  double old_frame = 0.0;
  double new_frame = 0.0;
};

// "OLD:NEW[,OLD:NEW...]" → pins, in the order given. Throws InputError on anything else.
std::vector<WarpPin> parse_warp_pins(std::string_view text);

// Keyframe retiming (--map). The first frame stays; each pin's OLD lands on its NEW, linear
// in between; after the last pin the motion plays on at its own speed. Pins must increase
// strictly in both columns, lie after the first frame (a pin of the first frame on itself
// is allowed and changes nothing) and name old frames inside the motion; else InputError.
WarpCurve map_warp(const Motion& motion, std::span<const WarpPin> pins);

// A map file (--map-file): rows of frame pairs NEW,OLD, as `kinema align` writes them
// (reference_frame,motion_frame): the warped motion's frame, then the frame of the motion
// it shows, which may be fractional. Lines that are empty or start with '#' are skipped, but
// for "# reference first frame: N", which says the first column counts from N (the
// reference's numbering; without it the first column counts as the motion does, as --map's
// NEW does). A first line of words is a header; a header naming the motion's or old column
// first (motion_frame,reference_frame; old,new) swaps the columns. Comma, tab or semicolon
// separated. Returns the rows as --map pins in the motion's numbering, for map_warp;
// InputError "path:line: ..." (subject "map_file") on anything else.
std::vector<WarpPin> parse_warp_map_file(std::string_view text, const std::string& path,
                                         int motion_first_frame);

// Uniform speed change (--speed): new frame i shows old frame speed·i. speed > 0, finite.
WarpCurve speed_warp(const Motion& motion, double speed);

// Resampling to another rate at the same duration (--fps), from motion.frames_per_second.
WarpCurve fps_warp(const Motion& motion, double new_frames_per_second);

// A warp as a caller asks for it, before there is a motion: one of a keyframe map, a speed
// change or a new rate (kinema's --map, --map-file, --speed, --fps), and the rate to read the
// motion at.
struct WarpRequest {
  enum class Kind { none, map, map_file, speed, fps };
  Kind kind = Kind::none;
  std::string map;       // "OLD:NEW[,OLD:NEW...]" (parse_warp_pins)
  std::string map_file;  // a path (parse_warp_map_file), read by make_warp_curve
  double speed = 0.0, fps = 0.0;
  std::optional<double> fps_in;  // the input's rate, when given (read_clip's frames_per_second)

  bool requested() const { return kind != Kind::none; }
};

// The requested curve over `motion`, at the rate it was read with. InputError on bad values.
// A map file's rows are map_warp's pins, but not marked as pins (a row a frame is a curve).
// Call only when the request is requested().
WarpCurve make_warp_curve(const Motion& motion, const WarpRequest& request);

// Samples motions of one skeleton between frames (as ozz's SamplingJob with its Context):
// how each bone's channels are interpolated is worked out once, when the sampler is made,
// and kept for every frame sampled. Refers to `skeleton`, which must outlive it.
class MotionSampler {
 public:
  explicit MotionSampler(const Skeleton& skeleton);
  MotionSampler(Skeleton&&) = delete;

  // One frame of `motion` at fractional index `old_frame` (clamped to the motion), written
  // to `out` (motion.channel_count values). `near` is the previous output frame (the Euler
  // triples closest to it are chosen) or empty, in which case the angles of the old frame
  // just below `old_frame` serve. std::invalid_argument when the motion's channels are not
  // the skeleton's, or `out` (or a non-empty `near`) is not one frame long.
  void sample(const Motion& motion, double old_frame, std::span<const double> near,
              std::span<double> out) const;

 private:
  struct Slerped {
    std::array<int, 3> channels;  // the bone's rotation channels, in application order
    std::array<Axis, 3> axes;
  };
  int channel_count_;
  std::vector<Slerped> slerped_;
  std::vector<int> linear_;  // every other channel
};

// MotionSampler(skeleton).sample(...), for one frame.
void sample_motion(const Skeleton& skeleton, const Motion& motion, double old_frame,
                   std::span<const double> near, std::span<double> out);

// The whole warped motion: frame i is sample_motion(old_frame_at(i)), each frame continuing
// the previous one. Keeps first_frame; frames_per_second is the curve's.
Motion warp_motion(const Skeleton& skeleton, const Motion& motion, const WarpCurve& curve);

}  // namespace kinema
