// The jobs over one clip that write a file: its joints' world positions (`kinema
// positions`), the clip retimed (`kinema warp`) and the clip as BVH (`kinema convert`); and
// what `kinema info` reads. Each is a request with validate() and run(), as RenderJob and
// AlignJob are: the CLI fills one from its options and prints, the Python module and the
// tests call the same. Errors are InputError "path: what is wrong", with a subject where one
// field is at fault.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "kinema/base/number_format.h"
#include "kinema/mocap/clip.h"
#include "kinema/mocap/io/read_clip.h"
#include "kinema/mocap/kinematics.h"
#include "kinema/mocap/timewarp.h"

namespace kinema {

// Called with each warning of lenient reading ("path:line: ..."), as the clip is read.
using WarningSink = std::function<void(const std::string&)>;

// read_clip, its warnings given to `warn` (when set) rather than kept in the clip.
Clip read_clip_warning(const std::string& first_path, const std::string& second_path,
                       const ReadOptions& options, const WarningSink& warn);

// How a job retiming its clip reads the paths: the input rate from `warp.fps_in`, the
// reading (--lenient, --bvh-translation) and chain options. One owner, so that warp,
// render, strip and batch read a clip alike.
ReadOptions job_read_options(const WarpRequest& warp, const MotionReadOptions& reading,
                             const ChainOptions& chain);

// Whether an output path names a BVH file (.bvh, any case).
bool is_bvh_path(const std::string& path);

// Writes `motion` of `clip` as BVH: as it is for a BVH clip, through bvh_from_acclaim for an
// ASF one. `digits`: Digits::computed for a warp's output (number_format.h). InputError for
// joint positions, which have no rotations.
void write_clip_as_bvh(const std::string& path, const Clip& clip, const Motion& motion,
                       Digits digits = Digits::exact);

// `clip` with its motion retimed by `warp` (make_warp_curve, warp_motion): what `kinema
// warp` writes and the Python module's Clip.warp returns.
Clip warp_clip(Clip clip, const WarpRequest& warp);

struct PositionsJob {
  std::string skeleton_path, motion_path;  // as read_clip takes them
  ReadOptions reading;
  // A .npy (a (frames, bones, 3) float64 array), anything else CSV; "-": CSV on standard
  // output (write_positions).
  std::string output_path = "-";

  // InputError for an output path that is not one (check_path, file.h).
  void validate() const;
  // Validates, reads the clip and writes its positions, whole or not at all.
  void run(const WarningSink& warn = {}) const;
};

struct WarpJob {
  std::string skeleton_path, motion_path;  // as read_clip takes them
  MotionReadOptions reading;
  ChainOptions chain;  // for joint positions (read_positions.h)
  WarpRequest warp;    // its fps_in is the input's rate
  // .amc for an Acclaim clip (or .bvh, to convert it), .bvh for a BVH clip, .npy or CSV for
  // joint positions; "-": standard output, in the clip's own format.
  std::string output_path;
  bool radians = false;  // an AMC's angles in radians (:RADIANS) rather than degrees

  // InputError with subject "warp" when no warp is asked for; for an output path that is
  // not one (check_path, file.h).
  void validate() const;
  // Validates, reads the clip, warps it and writes it in the format the clip and the output
  // name call for (InputError "output: ..." for one that cannot hold it), with the digits a
  // sampled value has (Digits::computed).
  void run(const WarningSink& warn = {}) const;
};

struct ConvertJob {
  std::string skeleton_path, motion_path;  // as read_clip takes them
  ReadOptions reading;
  std::string output_path;  // .bvh, or "-" for standard output

  // InputError for an output path that is not one (check_path, file.h), or (subject
  // "output") not .bvh.
  void validate() const;
  // Validates, reads the clip and writes it as BVH; a BVH's position channels that never
  // change go into the OFFSETs (without_constant_translations): what a rest pose shows.
  void run(const WarningSink& warn = {}) const;
};

struct InfoJob {
  std::string skeleton_path, motion_path;  // as read_clip takes them; the motion optional
  ReadOptions reading;                     // motion_required is false whatever it says

  struct Result {
    Clip clip;
    std::optional<Bounds> bounds;  // of the motion's figure, when it has frames
  };
  // InputError (subject "skeleton") for an empty skeleton path.
  void validate() const;
  // Validates, reads the clip and works out the figure's bounds.
  Result run(const WarningSink& warn = {}) const;
};

}  // namespace kinema
