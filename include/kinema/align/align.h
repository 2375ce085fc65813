// Aligning two performances in time: which frame of a motion matches each frame of a
// reference, found by dynamic time warping (dtw.h) and made into a warp curve.
//
// Features, per frame: the tips of the chosen joints in the root's frame, so that two takes
// in different places and facing different ways align: the root's position taken away, and
// turned about the up axis so that the figure faces one way (its facing is read from the
// left and right bones nearest the root, the hips, or, with none, the root's rotation);
// divided by the figure's height, so that a child aligns to an adult. Optionally each
// joint's velocity (heights per second), weighted. Both motions are first resampled to the
// higher of their two rates (warp_motion's slerp), and the curve is read back in each
// motion's own frames.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/align/dtw.h"
#include "kinema/mocap/clip.h"
#include "kinema/mocap/positions/read_positions.h"
#include "kinema/mocap/timewarp.h"

namespace kinema {

// The most frame pairs a band may hold: the DTW keeps a byte for each (docs/limits.md).
inline constexpr long long max_band_cells = 1'000'000'000;

struct AlignOptions {
  // Joint names and presets ("body": every joint but the root; "arms", "legs": the joints
  // whose names say a side and an arm or leg word, align_presets()). Empty: "body".
  std::vector<std::string> joints;
  double velocity_weight = 0.0;  // 0: positions alone
  // The band's half width in seconds; none: a tenth of the longer motion.
  std::optional<double> window_seconds;
  // The motion is a beginning of the reference: its end may meet any reference frame.
  bool open_end = false;
  // Slope limits of the curve: the motion is played at 1 / max_speed to max_speed.
  double max_speed = 4.0;
  // The curve's knot spacing, and the reach of each knot's least-squares fit.
  double smoothing_seconds = 0.1;

  // InputError with subject "velocity_weight", "window", "max_speed" or "smoothing".
  void validate() const;
};

// The preset names with what each selects, for help texts.
std::vector<std::pair<std::string, std::string>> align_presets();

// The bones of `skeleton` that `selection` names (AlignOptions::joints), in skeleton order.
// InputError (subject "joints") for a name that is neither a bone nor a preset, or when
// nothing is selected.
std::vector<int> select_joints(const Skeleton& skeleton, const std::vector<std::string>& selection);

// The features of every frame (see above) for the bones `joints`, whose tips are used.
FrameFeatures motion_features(const Skeleton& skeleton, const Motion& motion,
                              const std::vector<int>& joints, double velocity_weight);

// The local distances on a grid of at most `cells` × `cells` frame pairs, for a heat map:
// row r is reference frame r · step_rows, column c motion frame c · step_cols.
struct DistanceMap {
  int rows = 0, cols = 0;
  double step_rows = 1, step_cols = 1;  // in frames of the common rate
  std::vector<float> values;            // rows × cols
};

struct Alignment {
  // For each reference frame index that the motion reaches, the motion's fractional frame
  // index (both in their own rates and counting from 0).
  std::vector<double> motion_frames;
  double cost = 0.0;                     // the DTW cost: squared distances summed along the path
  std::vector<std::array<int, 2>> path;  // in frames of the common rate
  double common_frames_per_second = 0.0;
  int window_frames = 0;            // the band's half width, in frames of the common rate
  std::vector<std::string> joints;  // the names used
  DistanceMap map;
  // The first reference frame index (own rate) where the path runs along the band's edge,
  // away from the motions' ends: the best match may lie outside the window. None: it never does.
  std::optional<int> band_edge_at;
};

// Aligns `motion` to `reference`. Their skeletons may differ but must share the selected
// joints' names (those of `reference` that `motion` has too). InputError: no joint names
// shared ("joints"), an empty selection ("joints"), a band too narrow to join the two ends
// ("window"), a band of more than max_band_cells ("window"), a motion with fewer than two
// frames ("motion").
Alignment align_clips(const Clip& reference, const Clip& motion, const AlignOptions& options);

// The alignment as a warp of `motion` (WarpCurve's new frames are the reference's, at its
// rate; old frames the motion's).
WarpCurve alignment_warp(const Alignment& alignment, const Motion& reference);

// The warp as CSV: `# ` comment lines (the cost and `settings`, one per line, and the
// reference's first frame number, which the map-file reader takes), then
// reference_frame,motion_frame in each motion's own numbers, one row per reference frame.
std::string alignment_csv(const Alignment& alignment, const Motion& reference, const Motion& motion,
                          const std::vector<std::string>& settings);

// The time offsets (motion time minus reference time, seconds) summarised.
struct AlignSummary {
  double mean_offset_seconds = 0.0;
  double largest_offset_seconds = 0.0;  // signed, the largest in size
  int largest_at_frame = 0;             // the reference's frame number
  double largest_at_seconds = 0.0;
  int frames = 0;  // reference frames aligned
};
AlignSummary summarise(const Alignment& alignment, const Motion& reference, const Motion& motion);

// A warning when the path runs along the band's edge (Alignment::band_edge_at): the best
// match may lie outside the window, which should be widened. None when it does not.
std::optional<std::string> band_edge_warning(const Alignment& alignment, const Motion& reference);

// `kinema align`: reads both motions, aligns them and writes the CSV (atomically, or to
// standard output for "-").
struct AlignJob {
  std::string reference_first, reference_second;  // as read_clip takes them
  std::string motion_first, motion_second;        // the same; empty second for one file
  std::optional<double> reference_fps, motion_fps;
  MotionReadOptions reading;
  ChainOptions chain;
  AlignOptions options;
  std::string output_path;
  std::vector<std::string> settings;  // for the CSV's comment lines (the command line)

  struct Result {
    Alignment alignment;
    AlignSummary summary;
    std::vector<std::string> warnings;
  };
  void validate() const;
  Result run() const;
};

}  // namespace kinema
