#include "render_job.h"

#include <cstdio>
#include <filesystem>
#include <system_error>
#include <vector>

#include "commands.h"
#include "gl_option.h"
#include "kinema/error.h"
#include "kinema/file.h"
#include "kinema/image.h"
#include "kinema/render/video_module.h"
#include "kinema/text.h"
#include "kinema/timewarp.h"
#include "size_option.h"
#include "usage.h"
#include "validators.h"

namespace kinema::cli {
namespace {

// The library's words about a frame list, with the option that fixes it.
UsageError bad_frames(const InputError& e) {
  return UsageError(std::string("--frames: ") + e.what());
}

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

// The video options of a job whose output names a video; InputError naming the option for
// what does not fit.
render::VideoOptions make_video_options(const RenderOptions& o, const RenderJob& job,
                                        render::VideoFormat format) {
  const auto refuse = [&](const std::string& what) {
    throw UsageError(what + " does not go with video output (" + quote(job.output_pattern) + ")");
  };
  if (o.png_level) refuse("--png-level");
  if (job.frames.number_by_index) refuse("--number index (a video is one file)");
  if (has_frame_field(job.output_pattern))
    throw InputError("output " + quote(job.output_pattern) +
                     ": a video is one file, so its name has no %d field");
  const bool h264 = format == render::VideoFormat::mp4 || format == render::VideoFormat::mkv;
  if (!o.preset.empty() && !h264) throw UsageError("--preset is x264's, for .mp4 and .mkv");
  if (o.crf && format == render::VideoFormat::gif)
    throw UsageError("--crf does not apply to a GIF");
  render::VideoOptions video;
  video.path = format_frame_path(job.output_pattern, 0);  // "%%" is "%"
  video.format = format;
  video.frames_per_second = o.fps_out.value_or(render::default_frames_per_second(format));
  video.crf = o.crf.value_or(-1);
  video.preset = o.preset;
  const render::ClipOptions& clip = job.clip;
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
  return video;
}

// -o NAME.mp4 (.mkv, .webm, .gif): the motion (warped already, when asked) from --frames A:B,
// resampled to the video's rate, rendered into one file.
JobSummary run_video_job(const RenderJob& job, std::unique_ptr<render::Renderer>& renderer,
                         const JobRun& run) {
  render::VideoOptions video = *job.video;
  if (run.shard.count > 1)
    throw InputError("--shard does not go with video output (a video is one file; " +
                     quote(video.path) + ")");
  const Clip input = read_job_clip(job);
  const std::vector<int> frames = resolve_frames(job.frames, input.motion);
  if (!is_contiguous(frames))
    throw UsageError(
        "--frames with a STEP or gaps does not go with video output (a video has "
        "every frame; --fps-out sets its rate)");
  JobSummary summary;
  if (job.skip_existing && looks_whole(video.path)) {
    summary.skipped = 1;  // written whole or not at all (an AtomicFile): nothing to resume
    if (run.started) run.started(0);
    return summary;
  }

  // The video's frames are the motion's instants 0, 1/fps-out, 2/fps-out, ...: resampled as
  // --fps resamples (slerp), so that the video lasts as long as the motion. The labels still
  // count the motion's own frames.
  render::ClipOptions clip = job.clip;
  Motion shown = trim_motion(input.motion, frames.front(), frames.back());
  if (shown.frames_per_second != video.frames_per_second) {
    clip.label_frames_per_second = shown.frames_per_second;
    shown = warp_motion(input.skeleton, shown, fps_warp(shown, video.frames_per_second));
  }
  ensure_writable_directory(std::filesystem::path(video.path).parent_path().string());
  const render::ClipView view = render::ClipView::analyse(input.skeleton, shown, clip);
  if (!renderer) renderer = std::make_unique<render::Renderer>(run.gl);
  video.threads = run.threads;
  video.progress = run.progress;
  summary.frames_to_render = view.frame_count();
  if (run.started) run.started(summary.frames_to_render);
  const render::SequenceSummary done = render::video_module().render_video(view, *renderer, video);
  summary.frames_written = done.frames_written;
  summary.bytes_written = done.bytes_written;
  summary.seconds = done.seconds;
  return summary;
}

}  // namespace

std::vector<int> resolve_frames(const FrameSpec& spec, const Motion& motion) {
  try {
    return resolve_frame_list(spec.list, motion.first_frame,
                              motion.frame_number(motion.frame_count() - 1));
  } catch (const InputError& e) {
    throw bad_frames(e);
  }
}

void add_render_options(CLI::App& cmd, RenderOptions& o, WarpOptions& warp, bool with_output) {
  if (with_output) {
    cmd.add_option("-o,--output", o.output_pattern,
                   "Output file pattern; %05d becomes the frame number (AMC's, or from 0 for "
                   "BVH), the extension picks the format (.png, .jpg, .tif, .exr). A name "
                   "ending in .mp4, .mkv (H.264), .webm (VP9) or .gif writes one video file "
                   "instead (no %d field)")
        ->capture_default_str();
  }
  cmd.add_option("--size", o.size,
                 "Image size WIDTHxHEIGHT, each 1 to " + std::to_string(render::Renderer::max_size))
      ->capture_default_str();
  cmd.add_option("--frames", o.frames,
                 "Frames to render (AMC's numbers, or from 0 for BVH; of the warped motion when "
                 "warping), in this order: comma-separated N, A-B (inclusive) or A:B[:STEP] with "
                 "either end left out for the motion's, e.g. 1,50,100-200 or 1:300:10 (default: "
                 "every frame)");
  cmd.add_option("--number", o.number,
                 "What the output's %d field counts: frame (the frame number, as --frames "
                 "names it) or index (the frame's place in the --frames list, from "
                 "--start-number: a gapless sequence, as ffmpeg's image2 reader expects)")
      ->check(CLI::IsMember({"frame", "index"}))
      ->capture_default_str();
  cmd.add_option("--start-number", o.start_number,
                 "With --number index: the number of the first file (default 0)")
      ->check(CLI::Range(0, 1000000000));
  cmd.add_option("--camera", o.camera,
                 "follow: tracks the root, smoothed; fixed: frames the whole motion once")
      ->check(CLI::IsMember({"follow", "fixed"}))
      ->capture_default_str();
  cmd.add_option("--view", o.view,
                 "Where the camera looks from, relative to the root's travel from the first "
                 "frame to the last: side (three-quarters from the front of the figure's left "
                 "side), front (ahead of it: it walks towards you), top (from straight above, "
                 "the travel left to right, its left side up). A motion that hardly travels counts "
                 "as facing +Z "
                 "(Y-up data), as CMU's rest pose does")
      ->check(CLI::IsMember({"side", "front", "top"}))
      ->capture_default_str();
  cmd.add_option("--azimuth", o.azimuth,
                 "Camera angle around the up axis in degrees; 0 looks from +Z for Y-up data "
                 "(default: the --view's)")
      ->check(number_in());
  cmd.add_option("--elevation", o.elevation,
                 "Camera angle above the ground in degrees, -90 (from below) to 90 (from above)")
      ->check(number_in(-90.0, 90.0))
      ->default_str(CLI::detail::to_string(render::CameraOptions::default_elevation_deg) +
                    "; 90 with --view top");
  cmd.add_option("--distance", o.distance,
                 "Camera distance from its target in length units (default: fit the figure)")
      ->check(positive_number());
  cmd.add_option("--fov", o.fov, "Vertical field of view in degrees")
      ->check(number_in(1.0, 150.0))
      ->capture_default_str();
  cmd.add_flag("--ortho", o.ortho,
               "Orthographic projection: parallel rays, sizes independent of depth, the view "
               "fitted to the figure (--fov then only places the eye)");
  cmd.add_option("--background", o.background, "Background colour: #rrggbb or a name")
      ->capture_default_str();
  cmd.add_option("--bone-radius", o.bone_radius,
                 "Bone radius in length units (default: 2.2% of the figure's height)")
      ->check(positive_number());
  cmd.add_option("--up", o.up, "Up axis of the data (default: detected; Y for CMU)")
      ->check(CLI::IsMember({"x", "y", "z"}));
  add_warp_options(cmd, warp, /*required=*/false);
  cmd.add_flag("--label", o.label, "Burn the frame number and time into a corner");
  cmd.add_flag("--transparent", o.transparent,
               "Transparent background (RGBA). Composited over the --background colour, a\n"
               "frame gives back the opaque render exactly (PNG, TIFF: straight alpha;\n"
               "EXR: premultiplied linear), so choose the colour you will put it over");
  cmd.add_flag("--no-ground", o.no_ground, "Leave out the ground grid and the shadow");
  cmd.add_option("--png-level", o.png_level,
                 "PNG compression: 0 stores (fastest, largest), " +
                     std::to_string(default_png_level) +
                     " is fast (the default), 9 the smallest files")
      ->check(CLI::Range(min_png_level, max_png_level));
  cmd.add_flag("--skip-existing", o.skip_existing,
               "Leave out frames whose file exists (files are renamed into place whole), so "
               "a re-run resumes (a video: leave it out if its file exists)");
  const auto rate_text = [](render::VideoFormat format) {
    return std::to_string(int(render::default_frames_per_second(format)));
  };
  // Video output. Here rather than in render's own options, so that a manifest line may
  // set them too.
  CLI::Option_group* video = cmd.add_option_group(
      "Video",
      "For -o NAME.mp4, .mkv, .webm or .gif. The motion is resampled to --fps-out "
      "with the interpolation of --fps (slerp), so the video lasts as long as the "
      "motion (to one frame); labels show the motion's own frame numbers and time. "
      "MP4, MKV and WebM are yuv420p, which needs an even width and height: other "
      "sizes are refused (a GIF takes any). No --transparent");
  video
      ->add_option("--fps-out", o.fps_out,
                   "Frames per second of the video, 1 to 240 (default " +
                       rate_text(render::VideoFormat::mp4) + ", a GIF " +
                       rate_text(render::VideoFormat::gif) +
                       " and at most 50: its delays are in hundredths of a second)")
      ->check(number_in(1.0, 240.0));
  video
      ->add_option("--crf", o.crf,
                   "Quality, lower is better and larger: H.264 0..51 (default " +
                       std::to_string(render::default_h264_crf) +
                       ", close to the PNGs), VP9 0..63 (default " +
                       std::to_string(render::default_vp9_crf) + ")")
      ->check(CLI::Range(0, 63));
  video->add_option("--preset", o.preset,
                    std::string("x264's speed preset for MP4 and MKV, ultrafast ... veryslow "
                                "(default ") +
                        render::default_h264_preset +
                        ": faster than writing PNG frames, files about 7% larger than "
                        "medium's)");
}

void add_run_options(CLI::App& cmd, RunOptions& o, const std::string& shard_help) {
  cmd.add_option("--threads", o.threads,
                 "Threads that encode and write frames while the next ones render (default: "
                 "the CPUs this process may use)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd.add_flag("-q,--quiet", o.quiet, "Print nothing but errors");
  add_gl_option(cmd, o.gl);
  cmd.add_option("--shard", o.shard,
                 shard_help +
                     "; 'auto' takes I and N from a Slurm job array (SLURM_ARRAY_TASK_ID) or a "
                     "Kubernetes Indexed Job (JOB_COMPLETION_INDEX, with --shard-count)")
      ->type_name("I/N|auto")
      ->check([](const std::string& text) { return text.empty() ? "is empty (I/N or auto)" : ""; });
  cmd.add_option("--shard-count", o.shard_count,
                 "The number of shards for --shard auto in a Kubernetes Indexed Job (its "
                 "completions)")
      ->type_name("N")
      ->check([](const std::string& text) { return text.empty() ? "is empty" : ""; });
}

RenderJob make_render_job(const RenderOptions& o, const WarpChoice& warp) {
  RenderJob job;
  job.skeleton_path = o.skeleton_path;
  job.motion_path = o.motion_path;
  job.output_pattern = o.output_pattern;
  render::ClipOptions& clip = job.clip;
  parse_size("--size", o.size, clip.width, clip.height);
  clip.background = render::parse_color(o.background);
  clip.camera.mode = o.camera == "fixed" ? render::CameraMode::fixed : render::CameraMode::follow;
  clip.camera.view = o.view == "front" ? render::CameraView::front
                     : o.view == "top" ? render::CameraView::top
                                       : render::CameraView::side;
  clip.camera.azimuth_deg = o.azimuth;
  clip.camera.elevation_deg = o.elevation;
  clip.camera.distance = o.distance;
  clip.camera.fov_deg = o.fov;
  clip.camera.orthographic = o.ortho;
  if (o.bone_radius) clip.figure.bone_radius = *o.bone_radius;
  if (!o.up.empty()) clip.up = Axis(o.up[0] - 'x');
  clip.label = o.label;
  clip.transparent = o.transparent;
  clip.ground = !o.no_ground;
  try {
    job.frames.list = parse_frame_list(o.frames);
  } catch (const InputError& e) {
    throw bad_frames(e);
  }
  job.frames.number_by_index = o.number == "index";
  if (o.start_number && !job.frames.number_by_index)
    throw UsageError("--start-number goes with --number index");
  job.frames.start_number = o.start_number.value_or(0);
  job.warp = warp;
  // The pins' form needs no motion: a typing error fails before any clip is read.
  if (warp.kind == WarpChoice::Kind::map) parse_warp_pins(warp.map);
  job.png_level = o.png_level.value_or(default_png_level);
  job.skip_existing = o.skip_existing;
  if (const auto format = render::video_format_for_path(job.output_pattern)) {
    job.video = make_video_options(o, job, *format);
  } else if (o.fps_out || o.crf || !o.preset.empty()) {
    throw UsageError(
        "--fps-out, --crf and --preset are for video output (-o NAME.mp4, .mkv, .webm, .gif); "
        "frames are resampled with --fps");
  }
  return job;
}

void check_output_pattern(const std::string& pattern, int first_frame_number, int file_count,
                          bool transparent) {
  if (file_count > 1 && !has_frame_field(pattern)) {
    throw InputError("output pattern " + quote(pattern) + " has no %d field for " +
                     std::to_string(file_count) + " frames (e.g. out/walk_%05d.png)");
  }
  const std::string first_path = format_frame_path(pattern, first_frame_number);
  check_writable_format(first_path);
  if (transparent) {
    const std::string extension = std::filesystem::path(first_path).extension().string();
    if (extension == ".jpg" || extension == ".jpeg") {
      throw InputError(first_path + ": JPEG has no alpha channel; use .png for --transparent");
    }
  }
}

Shard resolve_shard(const std::string& text, const std::string& count_text) {
  if (!count_text.empty() && text != "auto") {
    throw UsageError("--shard-count goes with --shard auto (--shard I/N names its own count)");
  }
  if (text.empty()) return {};
  if (text != "auto") {
    try {
      return parse_shard(text);
    } catch (const InputError& e) {
      throw UsageError(std::string("--shard: ") + e.what());
    }
  }
  std::optional<int> count;
  try {
    if (!count_text.empty()) count = parse_shard_count(count_text);
  } catch (const InputError& e) {
    throw UsageError(std::string("--shard-count: ") + e.what());
  }
  if (!count && process_environment("JOB_COMPLETION_INDEX") &&
      !process_environment("SLURM_ARRAY_TASK_ID")) {
    throw UsageError(
        "--shard auto: JOB_COMPLETION_INDEX is set (a Kubernetes Indexed Job): give the Job's "
        "completions as --shard-count N");
  }
  try {
    return shard_from_environment(process_environment, count);
  } catch (const InputError& e) {
    throw UsageError(std::string("--shard auto: ") + e.what());
  }
}

Clip read_job_clip(const RenderJob& job) {
  Clip clip = load_clip(job.skeleton_path, job.motion_path, read_options(job.warp));
  if (job.warp.requested())
    clip.motion = warp_motion(clip.skeleton, clip.motion, make_warp_curve(clip.motion, job.warp));
  return clip;
}

JobSummary run_render_job(const RenderJob& job, std::unique_ptr<render::Renderer>& renderer,
                          const JobRun& run) {
  if (job.video) return run_video_job(job, renderer, run);
  // Every check that can fail comes before the first file is written.
  const Clip input = read_job_clip(job);
  const Skeleton& skeleton = input.skeleton;
  const Motion& motion = input.motion;
  const std::vector<int> frames = resolve_frames(job.frames, motion);
  const int total = int(frames.size());  // at most the motion's frames
  if (total == 0) throw InputError("the motion has no frames to render");
  check_output_pattern(job.output_pattern, file_number(job.frames, frames, 0), total,
                       job.clip.transparent);

  // This process's frames: its shard's block of the run, less the files already there
  // with --skip-existing. The view below still sees the whole motion (framing, floor and
  // camera path come from all of it), so every shard's files match a single run's.
  const ShardBlock block = shard_block(run.shard, total);
  std::vector<int> frame_indices, file_numbers;
  JobSummary summary;
  for (int k = block.begin; k < block.end; ++k) {
    const int number = file_number(job.frames, frames, std::size_t(k));
    // Only a regular file is a frame kinema wrote (a symlink there would be replaced); what
    // cannot be looked at counts as missing, and rendering it then reports the problem.
    if (job.skip_existing && looks_whole(format_frame_path(job.output_pattern, number))) {
      ++summary.skipped;
    } else {
      frame_indices.push_back(frames[std::size_t(k)] - motion.first_frame);
      file_numbers.push_back(number);
    }
  }
  summary.frames_to_render = int(frame_indices.size());

  const std::string first_path =
      format_frame_path(job.output_pattern, file_number(job.frames, frames, 0));
  ensure_writable_directory(std::filesystem::path(first_path).parent_path().string());
  const render::ClipView view = render::ClipView::analyse(skeleton, motion, job.clip);
  if (!renderer) renderer = std::make_unique<render::Renderer>(run.gl);

  render::SequenceOptions sequence;
  sequence.output_pattern = job.output_pattern;
  sequence.file_numbers = file_numbers;
  sequence.png_level = job.png_level;
  sequence.threads = run.threads;
  sequence.progress = run.progress;
  if (run.started) run.started(summary.frames_to_render);
  const render::SequenceSummary done =
      render::render_sequence(view, *renderer, frame_indices, sequence);
  summary.frames_written = done.frames_written;
  summary.bytes_written = done.bytes_written;
  summary.seconds = done.seconds;
  return summary;
}

std::string clock_text(double seconds) {
  const int s = int(seconds + 0.5);
  char text[32];
  std::snprintf(text, sizeof text, "%d:%02d", s / 60, s % 60);
  return text;
}

}  // namespace kinema::cli
