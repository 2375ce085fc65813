#include "kinema/render/strip_job.h"

#include <filesystem>
#include <fstream>

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/number_format.h"
#include "kinema/base/text.h"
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

// An alignment of another motion to the first: the warp that does it, and the plot's view.
struct Aligned {
  WarpCurve curve;
  std::shared_ptr<StripAlignment> view;
};

Aligned aligned(const Clip& clip, const Clip& other, const AlignOptions& align_options,
                const std::string& name, std::vector<std::string>& warnings) {
  Alignment alignment = align_clips(clip, other, align_options);
  if (alignment.band_edge_at)
    warnings.push_back(name + "the alignment runs along its window's edge from frame " +
                       std::to_string(clip.motion.first_frame + *alignment.band_edge_at) +
                       ": the warp may be wider than the window (strip --align-window)");
  auto view = std::make_shared<StripAlignment>();
  view->map = std::move(alignment.map);
  view->path = alignment.path;
  view->common_frames_per_second = alignment.common_frames_per_second;
  view->motion_frames_per_second = other.motion.frames_per_second;
  view->motion_first_frame = other.motion.first_frame;
  view->motion_frames = other.motion.frame_count();
  return {alignment_warp(alignment, clip.motion), view};
}

// The files a chain goes to (StripJob::chain), as in a scene: the first, then the others.
std::vector<bool> chain_takers(const StripJob& job) {
  std::vector<SceneInput> inputs{{job.skeleton_path, job.motion_path, job.source, ""}};
  inputs.insert(inputs.end(), job.after.begin(), job.after.end());
  return render::chain_takers(inputs);
}

Clip read_first(const StripJob& job, bool with_chain) {
  if (job.source) return *job.source;
  return read_clip(
      job.skeleton_path, job.motion_path,
      job_read_options(job.warp, job.reading, with_chain ? job.chain : ChainOptions{}));
}

// Another motion, at `rate` when given.
Clip read_other(const StripJob& job, const Clip& first, const SceneInput& input,
                std::optional<double> rate, bool with_chain, std::vector<std::string>& warnings) {
  if (input.source) {
    Clip clip = *input.source;
    if (rate) clip.motion.frames_per_second = *rate;
    return clip;
  }
  if (input.skeleton_path.empty()) {
    Clip clip{first.skeleton, {}, first.format, {}, {}};
    clip.motion = read_other_motion(first, input.motion_path, rate, job.reading, &warnings);
    return clip;
  }
  ReadOptions options;
  options.frames_per_second = rate;
  options.motion = job.reading;
  if (with_chain) options.chain = job.chain;
  Clip clip = read_clip(input.skeleton_path, input.motion_path, options);
  warnings.insert(warnings.end(), clip.warnings.begin(), clip.warnings.end());
  return clip;
}

// "a against b", "a against b and c", "a against b, c and d".
std::string against(const std::vector<std::string>& names) {
  std::string title = names[0] + " against ";
  for (std::size_t k = 1; k < names.size(); ++k)
    title += (k == 1 ? "" : k + 1 == names.size() ? " and " : ", ") + names[k];
  return title;
}

// What a strip shows, read: a clip per row (the first the original), their names, the
// title and the curve the plot shows.
struct StripMotions {
  std::vector<Clip> clips;
  std::vector<std::string> names;
  std::optional<WarpCurve> curve;
  StripOptions options;
  std::vector<std::string> warnings;
};

// The others aligned to the first, each as the rows then show it.
void align_others(const StripJob& job, StripMotions& m) {
  const bool one = m.clips.size() == 2;
  for (std::size_t k = 1; k < m.clips.size(); ++k) {
    Clip& other = m.clips[k];
    Aligned a =
        aligned(m.clips[0], other, job.align_options, one ? "" : m.names[k] + ": ", m.warnings);
    other.motion = warp_motion(other.skeleton, other.motion, a.curve);
    m.names[k] += " aligned";
    if (one) m.curve = std::move(a.curve), m.options.alignment = a.view;
  }
  m.options.title += ", aligned by DTW";
}

StripMotions read_motions(const StripJob& job) {
  StripMotions m;
  m.options = job.strip;
  const std::vector<bool> chain = job.chain.given() ? chain_takers(job) : std::vector<bool>{};
  const auto takes_chain = [&](std::size_t k) { return !chain.empty() && chain[k]; };
  // Every row's clip, so that `first` stays where it is as the others are added.
  m.clips.reserve(1 + std::max<std::size_t>(1, job.after.size()));
  m.clips.push_back(read_first(job, takes_chain(0)));
  const Clip& first = m.clips[0];
  m.warnings = first.warnings;
  m.names = job.row_names();
  if (job.after.empty()) {
    m.curve = make_warp_curve(first.motion, job.warp);
    Clip warped{
        first.skeleton, warp_motion(first.skeleton, first.motion, *m.curve), first.format, {}, {}};
    m.clips.push_back(std::move(warped));
    const std::string name =
        job.source ? job.source_name
                   : std::filesystem::path(first.format == ClipFormat::acclaim ? job.motion_path
                                                                               : job.skeleton_path)
                         .filename()
                         .string();
    m.options.title =
        name + ", warped with " + (job.warp_label.empty() ? describe(job.warp) : job.warp_label);
    return m;
  }
  for (std::size_t k = 0; k < job.after.size(); ++k) {
    std::optional<double> rate;
    if (!job.fps_after.empty()) rate = job.fps_after[job.fps_after.size() == 1 ? 0 : k];
    m.clips.push_back(
        read_other(job, m.clips[0], job.after[k], rate, takes_chain(k + 1), m.warnings));
  }
  warn_of_sizes(m.clips, m.names,
                [&](const std::string& warning) { m.warnings.push_back(warning); });
  m.options.title = against(m.names);
  if (job.align) align_others(job, m);
  return m;
}

// The checks of the other motions: their rates and the rows' names.
void check_others(const StripJob& job) {
  if (!job.fps_after.empty() && job.after.empty())
    throw InputError("the rate of the other motion goes with another motion", "fps_after");
  if (job.fps_after.size() > 1 && job.fps_after.size() != job.after.size())
    throw InputError(counted(long(job.fps_after.size()), "rate") + " for " +
                         counted(long(job.after.size()), "other motion") +
                         ": give one for all of them, or one each",
                     "fps_after");
  for (double rate : job.fps_after)
    if (!Motion::valid_frames_per_second(rate))
      throw InputError("frames per second must be from " +
                           number_text(Motion::min_frames_per_second) + " to " +
                           number_text(Motion::max_frames_per_second),
                       "fps_after");
  for (const SceneInput& input : job.after)
    if (!input.source && input.skeleton_path.empty() && input.motion_path.empty())
      throw InputError("another motion needs a file or a clip", "after");
  const std::size_t rows = job.after.empty() ? 2 : 1 + job.after.size();
  if (!job.names.empty() && job.names.size() != rows)
    throw InputError(counted(long(job.names.size()), "name") + " for " +
                         counted(long(rows), job.after.empty() ? "row" : "motion"),
                     "names");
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

std::vector<std::string> StripJob::row_names() const {
  if (!names.empty()) return names;
  if (after.empty()) return {"original", "warped"};
  std::vector<SceneInput> inputs{{skeleton_path, motion_path, source, ""}};
  if (source) inputs[0].name = std::filesystem::path(source_name).stem().string();
  inputs.insert(inputs.end(), after.begin(), after.end());
  return input_names(inputs);
}

void StripJob::validate() const {
  strip.clip.camera.validate();
  if (warp.requested() == !after.empty())
    throw InputError("a strip shows either a warp of the motion or other motions, one of them",
                     "warp");
  if (align && after.empty())
    throw InputError("aligning needs another motion to align to the first", "align");
  if (align) align_options.validate();
  if (!align && align_options.window_seconds)
    throw InputError("a window is for aligning (--align)", "align");
  check_others(*this);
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
  const StripMotions m = read_motions(*this);
  if (run.warn)
    for (const std::string& warning : m.warnings) run.warn(warning);
  // A warp's two rows are one motion: the clip's own colours; other motions, the scene's.
  std::vector<StripRow> rows;
  for (std::size_t k = 0; k < m.clips.size(); ++k)
    rows.push_back({&m.clips[k].skeleton, &m.clips[k].motion, m.names[k],
                    after.empty() ? std::optional(strip.clip.figure) : std::nullopt});
  ensure_writable_directory(std::filesystem::path(output_path).parent_path().string());
  if (!renderer) renderer = std::make_unique<Renderer>(run.gl);
  const auto progress = [&](int done, int total) {
    if (run.progress) run.progress(done, total);
  };
  const WarpCurve* shown_curve = m.curve ? &*m.curve : nullptr;
  if (video_options) {
    const StripAnimation animation(*renderer, rows, shown_curve, m.options,
                                   video_options->frames_per_second);
    video_module().write_video(*video_options, animation.width(), animation.height(),
                               animation.frame_count(), [&](int i) {
                                 Image frame = animation.frame(i);
                                 progress(i + 1, animation.frame_count());
                                 return frame;
                               });
    return;
  }
  const Image image = render_strip(*renderer, rows, shown_curve, m.options);
  progress(1, 1);
  write_image_atomic(output_path, image);
}

}  // namespace kinema::render
