// Before/after comparison strips: what a time warp did, or how motions compare (ground truth
// and predictions), in one picture.
//
// Rows mode: a row per motion, the original (or ground truth) first, each sampled at the same
// N instants (columns), so that the motion reads left to right and a column compares them at
// one moment. Every row of a column shares one camera (see StripCamera). A motion that has
// ended by a column's instant says so once, in its first cell past the end, and leaves the
// later ones empty. Overlay mode: one row, every other figure drawn over a translucent ghost
// of the first. Rows may have different skeletons and frame rates: a column shows each at
// its frame nearest the instant, in its own colours (scene_style, as a scene of the same
// motions draws them). Under the rows, when a warp curve
// is given, a plot of it: new frame against old frame (in seconds when the two rates
// differ, as after --fps, so that an unchanged speed is the identity), the pins marked, the
// identity dashed. For an alignment (strip --align), the plot lies over the DTW's frame
// distances as a heat map, with the DTW's path.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "kinema/align/align.h"
#include "kinema/mocap/motion.h"
#include "kinema/mocap/skeleton.h"
#include "kinema/mocap/timewarp.h"
#include "kinema/render/clip_view.h"
#include "kinema/render/renderer.h"
#include "kinema/render/scene_view.h"

namespace kinema::render {

enum class StripCamera {
  // One camera per column, shared by every row: it frames their figures at that instant, so
  // that they fill the cell and the rows stay comparable.
  column,
  // One camera for every cell, framing every whole motion (where they go over the clip).
  fixed,
};

// What the plot shows of an alignment: the warp curve's old frames are then the aligned
// motion's own (its rate and numbering, not the original's).
struct StripAlignment {
  DistanceMap map;                        // rows: reference, columns: motion (common rate)
  std::vector<std::array<int, 2>> path;   // the DTW path, in frames of the common rate
  double common_frames_per_second = 120;  // the rate they were compared at
  double motion_frames_per_second = 120;  // the motion before it was aligned
  int motion_first_frame = 1;
  int motion_frames = 0;
};

struct StripOptions {
  int columns = 6;
  int cell_width = 320;
  int cell_height = 240;
  bool overlay = false;
  std::string title;  // a line over the rows; empty for none
  StripCamera camera = StripCamera::column;
  // Style, background, camera angles. With no azimuth given the camera looks at the side of
  // the original's travel, so that it runs left to right.
  ClipOptions clip;
  float ghost_opacity = 0.3f;
  // With an alignment, the plot shows it (the curve must be the alignment's warp).
  std::shared_ptr<const StripAlignment> alignment;
};

// One row of a strip: a motion and its skeleton, which must outlive the strip.
struct StripRow {
  const Skeleton* skeleton = nullptr;
  const Motion* motion = nullptr;
  std::string name;                  // in the left margin (a video: in its cell)
  std::optional<FigureStyle> style;  // none: scene_style() of its place, from the clip's
};

// The instants (seconds from each motion's start) the columns show: evenly spaced from 0
// to `end_seconds`, the end of the longest motion.
std::vector<double> strip_instants(double end_seconds, int columns);
std::vector<double> strip_instants(const Motion& before, const Motion& after, int columns);

// The frame index of `motion` shown at `seconds` (nearest frame, clamped to the motion).
int frame_index_at(const Motion& motion, double seconds);

// Whether `motion` has ended by `seconds`: its last frame is more than half a frame before.
bool ended_at(const Motion& motion, double seconds);

// Renders the strip of `rows` (at least two) as one 8-bit RGB image. `curve` may be null
// (e.g. comparing with other recorded motions): then there is no plot. A curve is of the
// first row to the second, and goes with two rows only. InputError when the strip would be
// too large.
Image render_strip(Renderer& renderer, std::span<const StripRow> rows, const WarpCurve* curve,
                   const StripOptions& options);
// A motion before and after a warp: rows "original" and "warped" of one skeleton, both in
// the clip's own colours (options.clip.figure).
Image render_strip(Renderer& renderer, const Skeleton& skeleton, const Motion& before,
                   const Motion& after, const WarpCurve* curve, const StripOptions& options);

// The comparison as a video: the motions side by side, a cell each in the strip's order (or
// the overlay), each cell labelled with its name and the instant, all at the same instant in
// every frame, seen by one fixed camera (a camera that moved with each instant would pump in
// and out), and the warp curve beneath with a cursor at the current instant. Frame i shows
// i / frames_per_second seconds; there are as many frames as last the longest motion
// (Motion::duration_seconds). Width and height are even, as H.264 needs.
class StripAnimation {
 public:
  StripAnimation(Renderer& renderer, std::span<const StripRow> rows, const WarpCurve* curve,
                 const StripOptions& options, double frames_per_second);
  // A motion before and after a warp, as render_strip's two-row form.
  StripAnimation(Renderer& renderer, const Skeleton& skeleton, const Motion& before,
                 const Motion& after, const WarpCurve* curve, const StripOptions& options,
                 double frames_per_second);
  ~StripAnimation();
  StripAnimation(const StripAnimation&) = delete;
  StripAnimation& operator=(const StripAnimation&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  int frame_count() const { return frame_count_; }
  double frames_per_second() const { return frames_per_second_; }
  // Frame `index`, 8-bit RGB, width() x height(). Renders on the calling thread.
  Image frame(int index) const;

 private:
  struct Parts;
  Renderer* renderer_;
  const WarpCurve* curve_;
  StripOptions options_;
  double frames_per_second_;
  int width_ = 0, height_ = 0, frame_count_ = 0;
  std::unique_ptr<Parts> parts_;  // the rows, the view of their motions and the layout
};

}  // namespace kinema::render
