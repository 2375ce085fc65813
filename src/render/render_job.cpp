#include "kinema/render/render_job.h"

#include <filesystem>
#include <system_error>
#include <vector>

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/file_kind.h"
#include "kinema/base/text.h"
#include "kinema/image/image.h"
#include "kinema/video/video_module.h"

namespace kinema::render {
namespace {

// The frames of `motion` from number `first` to `last`, inclusive.
Motion trim_motion(const Motion& motion, long long first, long long last) {
  Motion trimmed = motion;
  const std::size_t begin = std::size_t(first - motion.first_frame) * motion.channel_count;
  const std::size_t end = std::size_t(last - motion.first_frame + 1) * motion.channel_count;
  trimmed.channels.assign(motion.channels.begin() + std::ptrdiff_t(begin),
                          motion.channels.begin() + std::ptrdiff_t(end));
  trimmed.first_frame = int(first);
  return trimmed;
}

// Only a whole regular file is one kinema wrote (a symlink there would be replaced, a file
// cut short is made again: looks_whole); what cannot be looked at counts as missing, and
// writing it then reports the problem.
bool exists_as_written(const std::string& path) {
  std::error_code unreadable;
  return std::filesystem::is_regular_file(std::filesystem::symlink_status(path, unreadable)) &&
         looks_whole(path);
}

// The video's frames are the motion's instants 0, 1/fps, 2/fps, ...: resampled as a warp
// to another rate resamples (slerp), so that the video lasts as long as the motion. The
// labels still count the motion's own frames.
Motion resample_for_video(const Clip& input, const std::vector<int>& frames, double fps,
                          ClipOptions& clip) {
  Motion shown = trim_motion(input.motion, frames.front(), frames.back());
  if (shown.frames_per_second != fps) {
    clip.label_frames_per_second = shown.frames_per_second;
    shown = warp_motion(input.skeleton, shown, fps_warp(shown, fps));
  }
  return shown;
}

JobSummary summary_of(JobSummary summary, const SequenceSummary& done) {
  summary.frames_written = done.frames_written;
  summary.bytes_written = done.bytes_written;
  summary.seconds = done.seconds;
  return summary;
}

JobSummary run_video(const RenderJob& job, VideoOptions video, std::unique_ptr<Renderer>& renderer,
                     const JobRun& run) {
  check_video_run(video, run);
  const Clip input = job.read_clip(run);
  const std::vector<int> frames = job.frames.resolve(input.motion);
  if (!is_contiguous(frames))
    throw InputError(
        "a step or gaps do not go with video output (a video has every frame; its frame "
        "rate sets how many)",
        "frames");
  if (const std::optional<JobSummary> skipped = video_skipped(job, video, run)) return *skipped;
  ClipOptions clip = job.clip;
  const Motion shown = resample_for_video(input, frames, video.frames_per_second, clip);
  const ClipView view = ClipView::analyse(input.skeleton, shown, clip);
  return render_frames_to_video({ClipFrames(view), view.frame_count(), view.options()},
                                std::move(video), renderer, run);
}

}  // namespace

std::vector<int> FrameSpec::resolve(const Motion& motion) const {
  try {
    return resolve_frame_list(list, motion.first_frame,
                              motion.frame_number(motion.frame_count() - 1));
  } catch (const InputError& e) {
    throw InputError(e.what(), "frames");
  }
}

std::optional<VideoOptions> RenderJob::video() const {
  const std::optional<VideoFormat> format = video_format_for_path(output_pattern);
  if (!format) {
    if (!audio.empty())
      throw InputError(
          "audio goes into a video: write NAME.mp4, .mkv or .webm (image frames have no sound; "
          "mux the audio with their video yourself)",
          "audio");
    if (fps_out || crf || !preset.empty())
      throw InputError(
          "a frame rate, crf and preset are for video output (NAME.mp4, .mkv, .webm, .gif); "
          "frames are resampled by a warp to another rate",
          fps_out ? "fps_out"
          : crf   ? "crf"
                  : "preset");
    return std::nullopt;
  }
  const auto refuse = [&](const std::string& what, const char* subject) {
    throw InputError(what + " does not go with video output (" + quote(output_pattern) + ")",
                     subject);
  };
  if (png_level) refuse("a PNG compression level", "png_level");
  if (frames.number_by_index)
    refuse("index (numbering files in order; a video is one file)", "number");
  if (has_frame_field(output_pattern))
    throw InputError(
        "output " + quote(output_pattern) + ": a video is one file, so its name has no %d field",
        "output");
  const bool h264 = *format == VideoFormat::mp4 || *format == VideoFormat::mkv;
  if (!preset.empty() && !h264)
    throw InputError("the preset is x264's, for .mp4 and .mkv", "preset");
  if (crf && *format == VideoFormat::gif) throw InputError("a crf does not apply to a GIF", "crf");
  VideoOptions video;
  video.path = format_frame_path(output_pattern, 0);  // "%%" is "%"
  video.format = *format;
  video.frames_per_second = fps_out.value_or(default_frames_per_second(*format));
  video.crf = crf.value_or(-1);
  video.preset = preset;
  video.audio = audio;
  video.audio_channels = audio_channels;
  check_video_options(video, clip.width, clip.height, clip.transparent);
  return video;
}

void RenderJob::validate() const {
  if (clip.width < 1 || clip.height < 1 || clip.width > Renderer::max_size ||
      clip.height > Renderer::max_size)
    throw InputError("the image size must be 1 to " + std::to_string(Renderer::max_size) +
                         " a side, not " + std::to_string(clip.width) + "x" +
                         std::to_string(clip.height),
                     "size");
  if (png_level && (*png_level < min_png_level || *png_level > max_png_level))
    throw InputError("the PNG compression level must be " + std::to_string(min_png_level) + " to " +
                         std::to_string(max_png_level),
                     "png_level");
  clip.camera.validate();
  // The pins' form needs no motion: a typing error fails before any clip is read.
  if (warp.kind == WarpRequest::Kind::map) parse_warp_pins(warp.map);
  video();
}

ReadOptions RenderJob::read_options() const { return job_read_options(warp, reading, chain); }

Clip RenderJob::read_clip(const JobRun& run) const {
  Clip clip = source ? *source : kinema::read_clip(skeleton_path, motion_path, read_options());
  if (run.warn)
    for (const std::string& warning : clip.warnings) run.warn(warning);
  if (warp.requested())
    clip.motion = warp_motion(clip.skeleton, clip.motion, make_warp_curve(clip.motion, warp));
  return clip;
}

JobSummary RenderJob::run(std::unique_ptr<Renderer>& renderer, const JobRun& run) const {
  validate();
  check_audio_count(*this, 1);
  if (const std::optional<VideoOptions> video_options = video())
    return run_video(*this, *video_options, renderer, run);
  // Every check that can fail comes before the first file is written.
  const Clip input = read_clip(run);
  const Motion& motion = input.motion;
  const FramePlan plan = plan_frames(*this, frames.resolve(motion), motion.first_frame, run);
  // The view sees the whole motion (framing, floor and camera path come from all of it), so
  // every shard's files match a single run's.
  const ClipView view = ClipView::analyse(input.skeleton, motion, clip);
  return render_plan(*this, plan, ClipFrames(view), renderer, run);
}

FramePlan plan_frames(const RenderJob& job, const std::vector<int>& resolved, int first_frame,
                      const JobRun& run) {
  const int total = int(resolved.size());
  if (total == 0) throw InputError("the motion has no frames to render", "frames");
  const int first_number = job.frames.file_number(resolved, 0);
  check_output_pattern(job.output_pattern, first_number, total, job.clip.transparent);
  // This process's frames: its shard's block of the run, less the files already there
  // with skip_existing.
  const ShardBlock block = shard_block(run.shard, total);
  FramePlan plan;
  for (int k = block.begin; k < block.end; ++k) {
    const int number = job.frames.file_number(resolved, std::size_t(k));
    if (job.skip_existing && exists_as_written(format_frame_path(job.output_pattern, number))) {
      ++plan.summary.skipped;
    } else {
      plan.frame_indices.push_back(resolved[std::size_t(k)] - first_frame);
      plan.file_numbers.push_back(number);
    }
  }
  plan.summary.frames_to_render = int(plan.frame_indices.size());
  const std::string first_path = format_frame_path(job.output_pattern, first_number);
  ensure_writable_directory(std::filesystem::path(first_path).parent_path().string());
  return plan;
}

JobSummary render_plan(const RenderJob& job, const FramePlan& plan, const FrameSource& source,
                       std::unique_ptr<Renderer>& renderer, const JobRun& run) {
  if (!renderer) renderer = std::make_unique<Renderer>(run.gl);
  SequenceOptions sequence;
  sequence.output_pattern = job.output_pattern;
  sequence.file_numbers = plan.file_numbers;
  sequence.png_level = job.png_level.value_or(default_png_level);
  sequence.threads = run.threads;
  sequence.progress = run.progress;
  if (run.started) run.started(plan.summary.frames_to_render);
  return summary_of(plan.summary, render_sequence(source, *renderer, plan.frame_indices, sequence));
}

JobSummary render_frames_to_video(const VideoFrames& frames, VideoOptions video,
                                  std::unique_ptr<Renderer>& renderer, const JobRun& run) {
  ensure_writable_directory(std::filesystem::path(video.path).parent_path().string());
  if (!renderer) renderer = std::make_unique<Renderer>(run.gl);
  video.threads = run.threads;
  video.progress = run.progress;
  JobSummary summary;
  summary.frames_to_render = frames.frame_count;
  if (run.started) run.started(summary.frames_to_render);
  return summary_of(summary, video_module().render_video(frames, *renderer, video));
}

void check_audio_count(const RenderJob& job, std::size_t motion_count) {
  if (job.audio.size() > motion_count)
    throw InputError(counted(long(job.audio.size()), "audio input") + " for " +
                         counted(long(motion_count), "motion") +
                         " (one per motion at most, in the motions' order)",
                     "audio");
}

void check_video_run(const VideoOptions& video, const JobRun& run) {
  if (run.shard.count > 1)
    throw InputError(
        "a video is one file, so it is not split into shards (" + quote(video.path) + ")", "shard");
}

std::optional<JobSummary> video_skipped(const RenderJob& job, const VideoOptions& video,
                                        const JobRun& run) {
  if (!job.skip_existing || !exists_as_written(video.path)) return std::nullopt;
  JobSummary summary;
  summary.skipped = 1;  // written whole or not at all (an AtomicFile): nothing to resume
  if (run.started) run.started(0);
  return summary;
}

void check_output_pattern(const std::string& pattern, int first_frame_number, int file_count,
                          bool transparent) {
  if (file_count > 1 && !has_frame_field(pattern)) {
    throw InputError("output pattern " + quote(pattern) + " has no %d field for " +
                         std::to_string(file_count) + " frames (e.g. out/walk_%05d.png)",
                     "output");
  }
  const std::string first_path = format_frame_path(pattern, first_frame_number);
  check_writable_format(first_path);
  if (transparent && file_kind_for_path(first_path) == FileKind::jpeg)
    throw InputError(first_path + ": JPEG has no alpha channel; use .png for transparency",
                     "transparent");
}

}  // namespace kinema::render
