#include <cmath>
#include <cstdio>

#include "kinema/align/align.h"
#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/number_format.h"
#include "kinema/base/text.h"
#include "kinema/mocap/io/read_clip.h"

namespace kinema {

namespace {

// Motion frames to 1e-4 frame: finer is rounding of the fit, not data. The curve's slope is
// at least 1 / max_speed (>= 0.01), so rows stay strictly increasing.
std::string frame_text(double frame) {
  std::string text;
  append_number(text, std::round(frame * 1e4) / 1e4, Digits::computed);
  return text;
}

}  // namespace

std::string alignment_csv(const Alignment& alignment, const Motion& reference, const Motion& motion,
                          const std::vector<std::string>& settings) {
  std::string csv = "# kinema align: the motion's frame shown at each reference frame\n# cost ";
  append_number(csv, alignment.cost, Digits::computed);
  csv += " (squared distances in figure heights, summed over " +
         std::to_string(alignment.path.size()) + " path steps)\n";
  csv += "# joints " + std::to_string(alignment.joints.size()) + ", window ";
  char window[32];
  std::snprintf(window, sizeof window, "%.3g",
                alignment.window_frames / alignment.common_frames_per_second);
  csv += window;
  csv += " s, compared at ";
  append_number(csv, alignment.common_frames_per_second, Digits::computed);
  csv += " frames/s\n";
  for (const std::string& setting : settings) csv += "# " + setting + "\n";
  csv += "# reference first frame: " + std::to_string(reference.first_frame) + "\n";
  csv += "reference_frame,motion_frame\n";
  for (std::size_t r = 0; r < alignment.motion_frames.size(); ++r)
    csv += std::to_string(reference.first_frame + int(r)) + "," +
           frame_text(motion.first_frame + alignment.motion_frames[r]) + "\n";
  return csv;
}

AlignSummary summarise(const Alignment& alignment, const Motion& reference, const Motion& motion) {
  AlignSummary summary;
  summary.frames = int(alignment.motion_frames.size());
  double sum = 0;
  for (int r = 0; r < summary.frames; ++r) {
    const double offset = alignment.motion_frames[std::size_t(r)] / motion.frames_per_second -
                          r / reference.frames_per_second;
    sum += offset;
    if (std::abs(offset) > std::abs(summary.largest_offset_seconds)) {
      summary.largest_offset_seconds = offset;
      summary.largest_at_frame = reference.first_frame + r;
      summary.largest_at_seconds = r / reference.frames_per_second;
    }
  }
  if (summary.frames) summary.mean_offset_seconds = sum / summary.frames;
  if (summary.largest_offset_seconds == 0.0) summary.largest_at_frame = reference.first_frame;
  return summary;
}

std::optional<std::string> band_edge_warning(const Alignment& alignment, const Motion& reference) {
  if (!alignment.band_edge_at) return std::nullopt;
  char text[200];
  std::snprintf(text, sizeof text,
                "the match runs along the window's edge from reference frame %d: the warp "
                "may be wider than the window of %.3g s; widen it",
                reference.first_frame + *alignment.band_edge_at,
                alignment.window_frames / alignment.common_frames_per_second);
  return text;
}

namespace {

bool positions_path(const std::string& path) {
  const auto ends = [&](std::string_view ext) {
    return path.size() > ext.size() &&
           equal_ignoring_case(std::string_view(path).substr(path.size() - ext.size()), ext);
  };
  return ends(".npy") || ends(".csv");
}

Clip read_one(const std::string& first, const std::string& second, std::optional<double> fps,
              const MotionReadOptions& reading, const ChainOptions& chain) {
  ReadOptions options;
  options.frames_per_second = fps;
  options.motion = reading;
  // A chain is for joint positions; the other motion may be of another format.
  if (second.empty() && positions_path(first)) options.chain = chain;
  return read_clip(first, second, options);
}

}  // namespace

void AlignJob::validate() const {
  options.validate();
  if (reference_first.empty() || motion_first.empty())
    throw InputError("aligning needs a reference and a motion", "motion");
  if (output_path.empty()) throw InputError("no output named", "output");
}

AlignJob::Result AlignJob::run() const {
  validate();
  const Clip reference = read_one(reference_first, reference_second, reference_fps, reading, chain);
  const Clip motion = read_one(motion_first, motion_second, motion_fps, reading, chain);
  Result result;
  result.warnings = reference.warnings;
  result.warnings.insert(result.warnings.end(), motion.warnings.begin(), motion.warnings.end());
  result.alignment = align_clips(reference, motion, options);
  result.summary = summarise(result.alignment, reference.motion, motion.motion);
  if (const std::optional<std::string> edge = band_edge_warning(result.alignment, reference.motion))
    result.warnings.push_back(*edge);
  write_file_atomic(output_path,
                    alignment_csv(result.alignment, reference.motion, motion.motion, settings));
  return result;
}

}  // namespace kinema
