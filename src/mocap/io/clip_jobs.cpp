#include "kinema/mocap/io/clip_jobs.h"

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/text.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/mocap/bvh/bvh.h"
#include "kinema/mocap/positions/write_positions.h"

namespace kinema {
namespace {

bool ends_with_ignoring_case(std::string_view text, std::string_view ending) {
  return text.size() > ending.size() &&
         equal_ignoring_case(text.substr(text.size() - ending.size()), ending);
}

// A warped clip to `path` in the format the clip and the path call for: joint positions as
// .npy or CSV (they have no rotations for a BVH or AMC); a BVH clip as BVH; an Acclaim one
// as AMC, or as BVH when the path says .bvh.
void write_warped(const std::string& path, const Clip& warped, bool radians) {
  const bool to_stdout = path == "-";
  if (warped.format == ClipFormat::positions) {
    if (is_bvh_path(path) || ends_with_ignoring_case(path, ".amc"))
      throw InputError(path +
                           ": warped joint positions are written as .npy or CSV (they have no "
                           "rotations for a BVH or AMC)",
                       "output");
    return write_positions(path, warped.skeleton, warped.motion);
  }
  if (warped.format == ClipFormat::bvh || (!to_stdout && is_bvh_path(path))) {
    if (!to_stdout && !is_bvh_path(path))
      throw InputError(path + ": a warped BVH is written as BVH; name it .bvh", "output");
    return write_clip_as_bvh(path, warped, warped.motion, Digits::computed);
  }
  // Computed digits: a sampled value's rounding is not data (number_format.h).
  write_amc(path, warped.motion, warped.skeleton, !radians, Digits::computed);
}

}  // namespace

Clip read_clip_warning(const std::string& first_path, const std::string& second_path,
                       const ReadOptions& options, const WarningSink& warn) {
  Clip clip = read_clip(first_path, second_path, options);
  if (warn)
    for (const std::string& warning : clip.warnings) warn(warning);
  clip.warnings.clear();
  return clip;
}

ReadOptions job_read_options(const WarpRequest& warp, const MotionReadOptions& reading,
                             const ChainOptions& chain) {
  ReadOptions options;
  options.frames_per_second = warp.fps_in;
  options.motion = reading;
  options.chain = chain;
  return options;
}

bool is_bvh_path(const std::string& path) { return is_bvh(path, ""); }

void write_clip_as_bvh(const std::string& path, const Clip& clip, const Motion& motion,
                       Digits digits) {
  if (clip.format == ClipFormat::positions)
    throw InputError(clip.skeleton.path +
                     ": joint positions have no rotations, and a BVH needs them: write them "
                     "with 'kinema positions' (CSV or .npy), or render them as they are");
  if (clip.format == ClipFormat::bvh) return write_bvh(path, clip.skeleton, motion, digits);
  const Clip converted = bvh_from_acclaim(clip.skeleton, motion);
  write_bvh(path, converted.skeleton, converted.motion, digits);
}

Clip warp_clip(Clip clip, const WarpRequest& warp) {
  const WarpCurve curve = make_warp_curve(clip.motion, warp);
  clip.motion = warp_motion(clip.skeleton, clip.motion, curve);
  return clip;
}

void PositionsJob::validate() const { check_path(output_path); }

void PositionsJob::run(const WarningSink& warn) const {
  validate();
  const Clip clip = read_clip_warning(skeleton_path, motion_path, reading, warn);
  write_positions(output_path, clip.skeleton, clip.motion);
}

void WarpJob::validate() const {
  if (!warp.requested())
    throw InputError("no warp is asked for (a map, a map file, a speed or a rate)", "warp");
  check_path(output_path);
}

void WarpJob::run(const WarningSink& warn) const {
  validate();
  Clip clip =
      read_clip_warning(skeleton_path, motion_path, job_read_options(warp, reading, chain), warn);
  write_warped(output_path, warp_clip(std::move(clip), warp), radians);
}

void ConvertJob::validate() const {
  check_path(output_path);
  if (output_path != "-" && !is_bvh_path(output_path))
    throw InputError(output_path + ": convert writes BVH; name the output .bvh", "output");
}

void ConvertJob::run(const WarningSink& warn) const {
  validate();
  const Clip read = read_clip_warning(skeleton_path, motion_path, reading, warn);
  const Clip clip = read.format == ClipFormat::bvh ? without_constant_translations(read) : read;
  write_clip_as_bvh(output_path, clip, clip.motion);
}

void InfoJob::validate() const {
  if (skeleton_path.empty()) throw InputError("no skeleton is given", "skeleton");
}

InfoJob::Result InfoJob::run(const WarningSink& warn) const {
  validate();
  ReadOptions options = reading;
  options.motion_required = false;
  Result result{read_clip_warning(skeleton_path, motion_path, options, warn), std::nullopt};
  if (result.clip.motion.frame_count() > 0)
    result.bounds = bounds(result.clip.skeleton, result.clip.motion);
  return result;
}

}  // namespace kinema
