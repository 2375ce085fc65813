#include "kinema/render/strip_job.h"

#include <filesystem>

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/number_format.h"
#include "kinema/image/image.h"
#include "kinema/mocap/io/read_clip.h"
#include "kinema/render/render_job.h"
#include "kinema/render/renderer.h"
#include "kinema/video/video_module.h"

namespace kinema::render {
namespace {

std::string number_text(double value) {
  std::string text;
  append_number(text, value, Digits::exact);
  return text;
}

// The warp in the library's words, for a title: "map 130:190", "speed 2", "fps 30".
std::string describe(const WarpRequest& warp) {
  switch (warp.kind) {
    case WarpRequest::Kind::map:
      return "map " + warp.map;
    case WarpRequest::Kind::map_file:
      return "map file " + warp.map_file;
    case WarpRequest::Kind::speed:
      return "speed " + number_text(warp.speed);
    case WarpRequest::Kind::fps:
      return "fps " + number_text(warp.fps);
    case WarpRequest::Kind::none:
      break;
  }
  return "";
}

// Aligns `after` to the clip's motion: the warp that does it, and the plot's view of it
// in `options`.
WarpCurve aligned(const Clip& clip, const Motion& after, StripOptions& options,
                  const AlignOptions& align_options, std::vector<std::string>& warnings) {
  const Clip other{clip.skeleton, after, clip.format, {}, {}};
  Alignment alignment = align_clips(clip, other, align_options);
  if (alignment.band_edge_at)
    warnings.push_back("the alignment runs along its window's edge from frame " +
                       std::to_string(clip.motion.first_frame + *alignment.band_edge_at) +
                       ": the warp may be wider than the window (strip --align-window)");
  auto view = std::make_shared<StripAlignment>();
  view->map = std::move(alignment.map);
  view->path = alignment.path;
  view->common_frames_per_second = alignment.common_frames_per_second;
  view->motion_frames_per_second = after.frames_per_second;
  view->motion_first_frame = after.first_frame;
  view->motion_frames = after.frame_count();
  options.alignment = view;
  options.after_name += " aligned";
  options.title += ", aligned by DTW";
  return alignment_warp(alignment, clip.motion);
}

}  // namespace

std::optional<VideoOptions> StripJob::video() const {
  const std::optional<VideoFormat> format = video_format_for_path(output_path);
  if (!format) {
    if (fps_out)
      throw InputError("a frame rate is for video output (NAME.mp4, .mkv, .webm, .gif)", "fps_out");
    return std::nullopt;
  }
  VideoOptions video;
  video.path = output_path;
  video.format = *format;
  video.frames_per_second = fps_out.value_or(default_frames_per_second(*format));
  return video;
}

void StripJob::validate() const {
  strip.clip.camera.validate();
  if (warp.requested() == !after_path.empty())
    throw InputError("a strip shows either a warp of the motion or another motion, one of them",
                     "warp");
  if (align && after_path.empty())
    throw InputError("aligning needs another motion to align to the first", "align");
  if (align) align_options.validate();
  if (!align && align_options.window_seconds)
    throw InputError("a window is for aligning (--align)", "align");
  if (fps_after && after_path.empty())
    throw InputError("the rate of the other motion goes with another motion", "fps_after");
  if (strip.columns < 1 || strip.columns > 64)
    throw InputError("columns must be 1 to 64, not " + std::to_string(strip.columns), "columns");
  if (strip.cell_width < 1 || strip.cell_height < 1 || strip.cell_width > Renderer::max_size ||
      strip.cell_height > Renderer::max_size)
    throw InputError("a cell must be 1 to " + std::to_string(Renderer::max_size) + " a side",
                     "cell");
  if (warp.kind == WarpRequest::Kind::map) parse_warp_pins(warp.map);
  if (!video()) check_writable_format(output_path);
}

void StripJob::run(const StripRun& run) const {
  std::unique_ptr<Renderer> renderer;
  this->run(renderer, run);
}

void StripJob::run(std::unique_ptr<Renderer>& renderer, const StripRun& run) const {
  validate();
  const std::optional<VideoOptions> video_options = video();
  const Clip clip =
      source ? *source
             : read_clip(skeleton_path, motion_path, job_read_options(warp, reading, chain));
  std::vector<std::string> warnings = clip.warnings;
  const Skeleton& skeleton = clip.skeleton;
  const Motion& before = clip.motion;
  const std::string name =
      source
          ? source_name
          : std::filesystem::path(clip.format == ClipFormat::acclaim ? motion_path : skeleton_path)
                .filename()
                .string();
  StripOptions options = strip;
  Motion after;
  std::optional<WarpCurve> curve;
  if (!after_path.empty()) {
    after = read_other_motion(clip, after_path, fps_after, reading, &warnings);
    options.before_name = name;
    options.after_name = std::filesystem::path(after_path).filename().string();
    options.title = options.before_name + " against " + options.after_name;
    if (align) {
      curve = aligned(clip, after, options, align_options, warnings);
      after = warp_motion(skeleton, after, *curve);
    }
  } else {
    curve = make_warp_curve(before, warp);
    after = warp_motion(skeleton, before, *curve);
    options.title = name + ", warped with " + (warp_label.empty() ? describe(warp) : warp_label);
  }
  if (run.warn)
    for (const std::string& warning : warnings) run.warn(warning);
  ensure_writable_directory(std::filesystem::path(output_path).parent_path().string());
  if (!renderer) renderer = std::make_unique<Renderer>(run.gl);
  const auto progress = [&](int done, int total) {
    if (run.progress) run.progress(done, total);
  };
  const WarpCurve* shown_curve = curve ? &*curve : nullptr;
  if (video_options) {
    const StripAnimation animation(*renderer, skeleton, before, after, shown_curve, options,
                                   video_options->frames_per_second);
    video_module().write_video(*video_options, animation.width(), animation.height(),
                               animation.frame_count(), [&](int i) {
                                 Image frame = animation.frame(i);
                                 progress(i + 1, animation.frame_count());
                                 return frame;
                               });
    return;
  }
  const Image image = render_strip(*renderer, skeleton, before, after, shown_curve, options);
  progress(1, 1);
  write_image_atomic(output_path, image);
}

}  // namespace kinema::render
