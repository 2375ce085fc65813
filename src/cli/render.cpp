// kinema render: a skeleton and a motion to one image per frame, with no display.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "commands.h"
#include "gl_option.h"
#include "interrupt.h"
#include "kinema/error.h"
#include "kinema/file.h"
#include "kinema/render/sequence.h"
#include "kinema/render/video.h"
#include "kinema/text.h"
#include "kinema/timewarp.h"
#include "render_job.h"
#include "usage.h"
#include "validators.h"

namespace kinema::cli {
namespace {

// What `kinema render` was asked for: one job, and how to run it.
struct Options {
  RenderOptions job;
  WarpOptions warp;
  RunOptions run;
  // Video output (.mp4, .mkv, .webm, .gif).
  double fps_out = 30.0;
  int crf = -1;
  std::string preset;
  CLI::Option* fps_out_option = nullptr;
  CLI::Option* crf_option = nullptr;
  CLI::Option* preset_option = nullptr;
  CLI::Option* png_level_option = nullptr;
};

// The frames of `motion` from AMC number `first` to `last`, inclusive.
Motion trim_motion(const Motion& motion, long long first, long long last) {
  Motion trimmed = motion;
  const std::size_t begin = std::size_t(first - motion.first_frame) * motion.channel_count;
  const std::size_t end = std::size_t(last - motion.first_frame + 1) * motion.channel_count;
  trimmed.channels.assign(motion.channels.begin() + std::ptrdiff_t(begin),
                          motion.channels.begin() + std::ptrdiff_t(end));
  trimmed.first_frame = int(first);
  return trimmed;
}

// "kinema: frame 12/130  40.1 frames/s  0:03 left", over itself, while frames are written.
std::function<void(const render::SequenceProgress&)> progress_line(int total) {
  const auto started = std::chrono::steady_clock::now();
  auto last_report = started;
  const auto seconds_since = [](auto t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  return [=](const render::SequenceProgress& now) mutable {
    if (seconds_since(last_report) <= 0.25) return;
    last_report = std::chrono::steady_clock::now();
    const int done = now.frames_written;
    const double rate = done / std::max(seconds_since(started), 1e-9);
    std::fprintf(stderr, "\rkinema: frame %d/%d  %.1f frames/s  %s left   ", done, total, rate,
                 rate > 0 ? clock_text((total - done) / rate).c_str() : "?:??");
    std::fflush(stderr);
  };
}

// -o NAME.mp4 (.mkv, .webm, .gif): the motion (warped already, when asked) from --frames A:B
// (consecutive `frames`), resampled to --fps-out, rendered into one video file.
void render_to_video(const Options& o, const RenderJob& job, render::VideoFormat format,
                     const Skeleton& skeleton, const Motion& motion,
                     const std::vector<int>& frames) {
  render::ClipOptions clip = job.clip;
  const auto refuse = [&](const std::string& what) {
    throw UsageError(what + " does not go with video output (" + quote(job.output_pattern) + ")");
  };
  if (!o.run.shard.empty() || !o.run.shard_count.empty()) refuse("--shard (a video is one file)");
  if (job.skip_existing) refuse("--skip-existing");
  if (*o.png_level_option) refuse("--png-level");
  if (!is_contiguous(frames))
    refuse("--frames with a STEP or gaps (a video has every frame; --fps-out sets its rate)");
  if (job.frames.number_by_index) refuse("--number index (a video is one file)");
  if (has_frame_field(job.output_pattern))
    throw InputError("output " + quote(job.output_pattern) +
                     ": a video is one file, so its name has no %d field");
  render::VideoOptions video;
  video.path = format_frame_path(job.output_pattern, 0);  // "%%" is "%"
  video.format = format;
  video.frames_per_second = o.fps_out;
  video.crf = o.crf;
  video.preset = o.preset;
  video.threads = o.run.threads;
  if (*o.preset_option &&
      !(format == render::VideoFormat::mp4 || format == render::VideoFormat::mkv))
    throw UsageError("--preset is x264's, for .mp4 and .mkv");
  if (*o.crf_option && format == render::VideoFormat::gif)
    throw UsageError("--crf does not apply to a GIF");
  try {
    render::check_video_options(video, clip.width, clip.height, clip.transparent);
  } catch (const InputError& e) {
    // The library's words, with the option that fixes it.
    const std::string what = e.what();
    if (clip.transparent) throw InputError(what + " (--transparent)");
    if (what.find("even width") != std::string::npos) throw InputError(what + " (--size)");
    if (what.find("frames per second") != std::string::npos)
      throw InputError(what + " (--fps-out)");
    throw;
  }

  // The video's frames are the motion's instants 0, 1/fps-out, 2/fps-out, ...: resampled as
  // --fps resamples (slerp), so that the video lasts as long as the motion. The labels still
  // count the motion's own frames.
  Motion shown = trim_motion(motion, frames.front(), frames.back());
  if (shown.frames_per_second != o.fps_out) {
    clip.label_frames_per_second = shown.frames_per_second;
    shown = warp_motion(skeleton, shown, fps_warp(shown, o.fps_out));
  }
  ensure_writable_directory(std::filesystem::path(video.path).parent_path().string());
  const render::ClipView view = render::ClipView::analyse(skeleton, shown, clip);
  render::Renderer renderer(to_gl_backend(o.run.gl));
  const bool progress = !o.run.quiet && ::isatty(STDERR_FILENO);
  if (progress) video.progress = progress_line(view.frame_count());
  const render::SequenceSummary summary = render::render_video(view, renderer, video);
  if (progress) std::fprintf(stderr, "\r%*s\r", 60, "");
  if (!o.run.quiet) {
    std::fprintf(stderr,
                 "kinema: wrote %s (%s, %dx%d, %d frames at %g frames/s, %.3f s) in %.1f s, %.1f "
                 "frames/s, %.1f KB\n",
                 escape_for_terminal(video.path).c_str(), render::video_format_name(format),
                 clip.width, clip.height, summary.frames_written, o.fps_out,
                 summary.frames_written / o.fps_out, summary.seconds,
                 summary.frames_written / std::max(summary.seconds, 1e-9),
                 double(summary.bytes_written) / 1000.0);
  }
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Render a motion to one image per frame (OpenGL in software, no display needed)");
  add_clip_arguments(*cmd, o->job.skeleton_path, o->job.motion_path);
  add_render_options(*cmd, o->job, o->warp, /*with_output=*/true);
  add_run_options(*cmd, o->run,
                  "Render only shard I of N (from 0) of the frames: a contiguous block of the "
                  "--frames list, the same pixels as in a single run");
  o->png_level_option = cmd->get_option("--png-level");
  CLI::Option_group* video = cmd->add_option_group(
      "Video",
      "For -o NAME.mp4, .mkv, .webm or .gif. The motion is resampled to --fps-out "
      "with the interpolation of --fps (slerp), so the video lasts as long as the "
      "motion (to one frame); labels show the motion's own frame numbers and time. "
      "MP4, MKV and WebM are yuv420p, which needs an even width and height: other "
      "sizes are refused (a GIF takes any). No --transparent");
  o->fps_out_option =
      video
          ->add_option("--fps-out", o->fps_out,
                       "Frames per second of the video, 1 to 240 (a GIF at most 50: its delays "
                       "are in hundredths of a second)")
          ->check(number_in(1.0, 240.0))
          ->capture_default_str();
  o->crf_option = video
                      ->add_option("--crf", o->crf,
                                   "Quality, lower is better and larger: H.264 0..51 (default " +
                                       std::to_string(render::default_h264_crf) +
                                       ", close to the PNGs), VP9 0..63 (default " +
                                       std::to_string(render::default_vp9_crf) + ")")
                      ->check(CLI::Range(0, 63));
  o->preset_option =
      video->add_option("--preset", o->preset,
                        std::string("x264's speed preset for MP4 and MKV, ultrafast ... veryslow "
                                    "(default ") +
                            render::default_h264_preset +
                            ": faster than writing PNG frames, files about 7% larger than "
                            "medium's)");

  cmd->callback([o] {
    const RenderJob job = make_render_job(o->job, warp_choice(o->warp));
    if (const auto format = render::video_format_for_path(job.output_pattern)) {
      const Clip input = read_job_clip(job);
      render_to_video(*o, job, *format, input.skeleton, input.motion,
                      resolve_frames(job.frames, input.motion));
      return;
    }
    if (*o->fps_out_option || *o->crf_option || *o->preset_option) {
      throw UsageError(
          "--fps-out, --crf and --preset are for video output (-o NAME.mp4, .mkv, .webm, .gif); "
          "frames are resampled with --fps");
    }
    JobRun run;
    run.gl = to_gl_backend(o->run.gl);
    run.shard = resolve_shard(o->run.shard, o->run.shard_count);
    run.threads = o->run.threads;

    const bool progress = !o->run.quiet && ::isatty(STDERR_FILENO);
    const auto seconds_since = [](auto t) {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    };
    auto started = std::chrono::steady_clock::now();
    auto last_report = started;
    int todo = 0;
    run.started = [&](int frames_to_render) {
      todo = frames_to_render;
      frames_total = todo;
      started = last_report = std::chrono::steady_clock::now();
    };
    if (progress) {
      run.progress = [&](const render::SequenceProgress& now) {
        if (seconds_since(last_report) <= 0.25) return;
        last_report = std::chrono::steady_clock::now();
        const int done = now.frames_written;
        const double rate = done / std::max(seconds_since(started), 1e-9);
        std::fprintf(stderr, "\rkinema: frame %d/%d  %.1f frames/s  %s left   ", done, todo, rate,
                     rate > 0 ? clock_text((todo - done) / rate).c_str() : "?:??");
        std::fflush(stderr);
      };
    }
    std::unique_ptr<render::Renderer> renderer;
    const JobSummary summary = run_render_job(job, renderer, run);
    const int done = summary.frames_written;
    const long long bytes = summary.bytes_written;
    if (progress) std::fprintf(stderr, "\r%*s\r", 60, "");
    if (!o->run.quiet) {
      const double elapsed = summary.seconds;
      std::string part;
      if (!o->run.shard.empty()) {
        part +=
            ", shard " + std::to_string(run.shard.index) + "/" + std::to_string(run.shard.count);
      }
      if (job.skip_existing)
        part += ", skipped " + std::to_string(summary.skipped) + " that existed";
      std::fprintf(stderr,
                   "kinema: wrote %d frame%s (%dx%d) to %s in %.1f s, %.1f frames/s, "
                   "%.1f KB/frame%s\n",
                   done, done == 1 ? "" : "s", job.clip.width, job.clip.height,
                   escape_for_terminal(job.output_pattern).c_str(), elapsed,
                   done / std::max(elapsed, 1e-9), double(bytes) / 1000.0 / std::max(done, 1),
                   part.c_str());
    }
  });
}

}  // namespace kinema::cli
