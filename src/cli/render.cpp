// kinema render: a skeleton and a motion to one image per frame, with no display.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "commands.h"
#include "gl_option.h"
#include "interrupt.h"
#include "kinema/error.h"
#include "kinema/file.h"
#include "kinema/image.h"
#include "kinema/mocap.h"
#include "kinema/render/clip.h"
#include "kinema/render/sequence.h"
#include "kinema/render/video.h"
#include "kinema/shard.h"
#include "kinema/text.h"
#include "kinema/timewarp.h"
#include "size_option.h"
#include "validators.h"
#include "warp_options.h"

namespace kinema::cli {
namespace {

struct FrameRange {
  long long first = 0, last = 0, step = 1;  // AMC frame numbers, inclusive
};

// "A:B", "A:B:STEP", "A" (one frame), "A:" or ":B" (to the end, from the start).
FrameRange parse_frames(const std::string& text, const Motion& motion) {
  const int first = motion.first_frame, last = motion.frame_number(motion.frame_count() - 1);
  FrameRange range{first, last, 1};
  const auto bad = [&](const std::string& why) {
    return InputError("--frames " + quote(text) + ": " + why);
  };
  // Wider than the frame numbers, so that a number beyond them is outside the motion.
  const auto number = [&](const std::string& part, long long fallback) {
    if (part.empty()) return fallback;
    long long value = 0;
    if (!parse_number(part, value)) throw bad("expected A:B or A:B:STEP with frame numbers");
    return value;
  };
  if (text.empty()) return range;
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) {
    range.first = range.last = number(text, first);
  } else {
    const std::size_t second = text.find(':', colon + 1);
    range.first = number(text.substr(0, colon), first);
    range.last = number(text.substr(colon + 1, second == std::string::npos ? std::string::npos
                                                                           : second - colon - 1),
                        last);
    if (second != std::string::npos) range.step = number(text.substr(second + 1), 1);
  }
  if (range.step < 1) throw bad("the step must be at least 1");
  if (range.first > range.last) throw bad("the first frame is after the last");
  if (range.first < first || range.last > last) {
    throw bad("outside the motion, which has frames " + std::to_string(first) + " to " +
              std::to_string(last));
  }
  return range;
}

// The shard --shard (and --shard-count) name; the whole run without --shard.
Shard resolve_shard(const std::string& text, const std::string& count_text) {
  if (!count_text.empty() && text != "auto") {
    throw InputError("--shard-count goes with --shard auto (--shard I/N names its own count)");
  }
  if (text.empty()) return {};
  if (text != "auto") {
    try {
      return parse_shard(text);
    } catch (const InputError& e) {
      throw InputError(std::string("--shard: ") + e.what());
    }
  }
  std::optional<int> count;
  try {
    if (!count_text.empty()) count = parse_shard_count(count_text);
  } catch (const InputError& e) {
    throw InputError(std::string("--shard-count: ") + e.what());
  }
  if (!count && process_environment("JOB_COMPLETION_INDEX") &&
      !process_environment("SLURM_ARRAY_TASK_ID")) {
    throw InputError(
        "--shard auto: JOB_COMPLETION_INDEX is set (a Kubernetes Indexed Job): give the Job's "
        "completions as --shard-count N");
  }
  try {
    return shard_from_environment(process_environment, count);
  } catch (const InputError& e) {
    throw InputError(std::string("--shard auto: ") + e.what());
  }
}

std::string clock(double seconds) {
  const int s = int(seconds + 0.5);
  char text[32];
  std::snprintf(text, sizeof text, "%d:%02d", s / 60, s % 60);
  return text;
}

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
                 rate > 0 ? clock((total - done) / rate).c_str() : "?:??");
    std::fflush(stderr);
  };
}

// What `kinema render` was asked for.
struct RenderOptions {
  std::string skeleton_path, motion_path;
  std::string output_pattern = "out/frame_%05d.png";
  std::string size = "640x480";
  std::string frames;
  std::string camera = "follow";
  std::optional<double> azimuth, distance, bone_radius;
  WarpOptions warp;
  double elevation = 12.0, fov = 35.0;
  std::string background = "#f3f2ee";
  std::string up;
  bool label = false, transparent = false, quiet = false, no_ground = false;
  int png_level = default_png_level;
  // One encoder per core, beside llvmpipe's one rasteriser thread per core: on the CMU
  // walk at 640x480 (2 cores, shared and loaded) 2 encoders ran 1.22x today's single
  // writer thread (median of 5 interleaved runs), 1 encoder 1.07x; with LP_NUM_THREADS=1
  // 1.19x and 1.06x, with 0 1.07x and 1.01x (bench/RESULTS.md).
  int threads = render::usable_cpu_count();
  std::string shard, shard_count;
  bool skip_existing = false;
  std::string gl = "auto";
  // Video output (.mp4, .mkv, .webm, .gif).
  double fps_out = 30.0;
  int crf = -1;
  std::string preset;
  CLI::Option* fps_out_option = nullptr;
  CLI::Option* crf_option = nullptr;
  CLI::Option* preset_option = nullptr;
  CLI::Option* png_level_option = nullptr;
};

// -o NAME.mp4 (.mkv, .webm, .gif): the motion (warped already, when asked) from --frames A:B,
// resampled to --fps-out, rendered into one video file.
void render_to_video(const RenderOptions& o, render::VideoFormat format, const Skeleton& skeleton,
                     const Motion& motion, const FrameRange& range, render::ClipOptions clip) {
  const auto refuse = [&](const std::string& what) {
    throw InputError(what + " does not go with video output (" + quote(o.output_pattern) + ")");
  };
  if (!o.shard.empty() || !o.shard_count.empty()) refuse("--shard (a video is one file)");
  if (o.skip_existing) refuse("--skip-existing");
  if (*o.png_level_option) refuse("--png-level");
  if (range.step != 1) refuse("--frames with a STEP (--fps-out sets the video's rate)");
  if (has_frame_field(o.output_pattern))
    throw InputError("output " + quote(o.output_pattern) +
                     ": a video is one file, so its name has no %d field");
  render::VideoOptions video;
  video.path = format_frame_path(o.output_pattern, 0);  // "%%" is "%"
  video.format = format;
  video.frames_per_second = o.fps_out;
  video.crf = o.crf;
  video.preset = o.preset;
  video.threads = o.threads;
  if (*o.preset_option &&
      !(format == render::VideoFormat::mp4 || format == render::VideoFormat::mkv))
    throw InputError("--preset is x264's, for .mp4 and .mkv");
  if (*o.crf_option && format == render::VideoFormat::gif)
    throw InputError("--crf does not apply to a GIF");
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
  Motion shown = trim_motion(motion, range.first, range.last);
  if (shown.frames_per_second != o.fps_out) {
    clip.label_frames_per_second = shown.frames_per_second;
    shown = warp_motion(skeleton, shown, fps_warp(shown, o.fps_out));
  }
  ensure_writable_directory(std::filesystem::path(video.path).parent_path().string());
  const render::ClipView view = render::ClipView::analyse(skeleton, shown, clip);
  render::Renderer renderer(to_gl_backend(o.gl));
  const bool progress = !o.quiet && ::isatty(STDERR_FILENO);
  if (progress) video.progress = progress_line(view.frame_count());
  const render::SequenceSummary summary = render::render_video(view, renderer, video);
  if (progress) std::fprintf(stderr, "\r%*s\r", 60, "");
  if (!o.quiet) {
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
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Render a motion to one image per frame (OpenGL in software, no display needed)");
  add_clip_arguments(*cmd, o->skeleton_path, o->motion_path);
  cmd->add_option("-o,--output", o->output_pattern,
                  "Output file pattern; %05d becomes the frame number (AMC's, or from 0 for "
                  "BVH), the extension picks the format (.png, .jpg, .tif, .exr). A name ending "
                  "in .mp4, .mkv (H.264), .webm (VP9) or .gif writes one video file instead (no "
                  "%d field)")
      ->capture_default_str();
  cmd->add_option("--size", o->size, "Image size WIDTHxHEIGHT, each 1 to 16384")
      ->capture_default_str();
  cmd->add_option("--frames", o->frames,
                  "Frame numbers A:B[:STEP] (AMC's, or from 0 for BVH), inclusive, of the warped "
                  "motion when warping "
                  "(default: every frame)");
  cmd->add_option("--camera", o->camera,
                  "follow: tracks the root, smoothed; fixed: frames the whole motion once")
      ->check(CLI::IsMember({"follow", "fixed"}))
      ->capture_default_str();
  cmd->add_option("--azimuth", o->azimuth,
                  "Camera angle around the up axis in degrees; 0 looks from +Z for Y-up data "
                  "(default: three-quarter view of the direction of travel)")
      ->check(number_in());
  cmd->add_option("--elevation", o->elevation, "Camera angle above the ground in degrees")
      ->check(number_in(-89.0, 89.0))
      ->capture_default_str();
  cmd->add_option("--distance", o->distance,
                  "Camera distance from its target in length units (default: fit the figure)")
      ->check(positive_number());
  cmd->add_option("--fov", o->fov, "Vertical field of view in degrees")
      ->check(number_in(1.0, 150.0))
      ->capture_default_str();
  cmd->add_option("--background", o->background, "Background colour: #rrggbb or a name")
      ->capture_default_str();
  cmd->add_option("--bone-radius", o->bone_radius,
                  "Bone radius in length units (default: 2.2% of the figure's height)")
      ->check(positive_number());
  cmd->add_option("--up", o->up, "Up axis of the data (default: detected; Y for CMU)")
      ->check(CLI::IsMember({"x", "y", "z"}));
  add_warp_options(*cmd, o->warp, /*required=*/false);
  cmd->add_flag("--label", o->label, "Burn the frame number and time into a corner");
  cmd->add_flag("--transparent", o->transparent,
                "Transparent background (RGBA). Composited over the --background colour, a\n"
                "frame gives back the opaque render exactly (PNG, TIFF: straight alpha;\n"
                "EXR: premultiplied linear), so choose the colour you will put it over");
  cmd->add_flag("--no-ground", o->no_ground, "Leave out the ground grid and the shadow");
  o->png_level_option =
      cmd->add_option(
             "--png-level", o->png_level,
             "PNG compression: 0 stores (fastest, largest), 1 is fast (the default), 9 the "
             "smallest files")
          ->check(CLI::Range(min_png_level, max_png_level))
          ->capture_default_str();
  cmd->add_option("--threads", o->threads,
                  "Threads that encode and write frames while the next ones render (default: "
                  "the CPUs this process may use)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", o->quiet, "Print nothing but errors");
  add_gl_option(*cmd, o->gl);
  cmd->add_option("--shard", o->shard,
                  "Render only shard I of N (from 0) of the frames: a contiguous block, the same "
                  "pixels as in a single run; 'auto' takes I and N from a Slurm job array "
                  "(SLURM_ARRAY_TASK_ID) or a Kubernetes Indexed Job (JOB_COMPLETION_INDEX, "
                  "with --shard-count)")
      ->type_name("I/N|auto");
  cmd->add_option("--shard-count", o->shard_count,
                  "The number of shards for --shard auto in a Kubernetes Indexed Job (its "
                  "completions)")
      ->type_name("N");
  cmd->add_flag("--skip-existing", o->skip_existing,
                "Leave out frames whose file exists (files are renamed into place whole), so "
                "a re-run resumes");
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
    // Every check that can fail comes before the first file is written.
    render::ClipOptions clip;
    parse_size("--size", o->size, clip.width, clip.height);
    clip.background = render::parse_color(o->background);
    clip.camera.mode =
        o->camera == "fixed" ? render::CameraMode::fixed : render::CameraMode::follow;
    clip.camera.azimuth_deg = o->azimuth;
    clip.camera.elevation_deg = o->elevation;
    clip.camera.distance = o->distance;
    clip.camera.fov_deg = o->fov;
    if (o->bone_radius) clip.figure.bone_radius = *o->bone_radius;
    if (!o->up.empty()) clip.up = Axis(o->up[0] - 'x');
    clip.label = o->label;
    clip.transparent = o->transparent;
    clip.ground = !o->no_ground;
    Clip input = read_clip(o->skeleton_path, o->motion_path);
    const Skeleton& skeleton = input.skeleton;
    Motion& motion = input.motion;
    apply_input_rate(motion, o->warp);
    // A warp renders the retimed motion directly; --frames then counts its frames.
    if (o->warp.requested())
      motion = warp_motion(skeleton, motion, make_warp_curve(motion, o->warp));
    const FrameRange range = parse_frames(o->frames, motion);
    if (const auto format = render::video_format_for_path(o->output_pattern)) {
      render_to_video(*o, *format, skeleton, motion, range, clip);
      return;
    }
    if (*o->fps_out_option || *o->crf_option || *o->preset_option) {
      throw InputError(
          "--fps-out, --crf and --preset are for video output (-o NAME.mp4, .mkv, .webm, .gif); "
          "frames are resampled with --fps");
    }
    const int total = int((range.last - range.first) / range.step + 1);  // within the motion
    if (total > 1 && !has_frame_field(o->output_pattern)) {
      throw InputError("output pattern " + quote(o->output_pattern) + " has no %d field for " +
                       std::to_string(total) + " frames (e.g. out/walk_%05d.png)");
    }
    const Shard shard = resolve_shard(o->shard, o->shard_count);
    const std::string first_path = format_frame_path(o->output_pattern, int(range.first));
    check_writable_format(first_path);
    if (o->transparent) {
      const std::string extension = std::filesystem::path(first_path).extension().string();
      if (extension == ".jpg" || extension == ".jpeg") {
        throw InputError(first_path + ": JPEG has no alpha channel; use .png for --transparent");
      }
    }

    // This process's frames: its shard's block of the run, less the files already there
    // with --skip-existing. The view below still sees the whole motion (framing, floor and
    // camera path come from all of it), so every shard's files match a single run's.
    const ShardBlock block = shard_block(shard, total);
    std::vector<int> frame_indices;
    int skipped = 0;
    for (int k = block.begin; k < block.end; ++k) {  // counted: a large step cannot overflow
      const int number = int(range.first + k * range.step);
      // Only a regular file is a frame kinema wrote (a symlink there would be replaced); what
      // cannot be looked at counts as missing, and rendering it then reports the problem.
      std::error_code unreadable;
      if (o->skip_existing && std::filesystem::is_regular_file(std::filesystem::symlink_status(
                                  format_frame_path(o->output_pattern, number), unreadable))) {
        ++skipped;
      } else {
        frame_indices.push_back(number - motion.first_frame);
      }
    }
    const int todo = int(frame_indices.size());

    ensure_writable_directory(std::filesystem::path(first_path).parent_path().string());
    const render::ClipView view = render::ClipView::analyse(skeleton, motion, clip);
    render::Renderer renderer(to_gl_backend(o->gl));

    const bool progress = !o->quiet && ::isatty(STDERR_FILENO);
    render::SequenceOptions sequence;
    sequence.output_pattern = o->output_pattern;
    sequence.png_level = o->png_level;
    sequence.threads = o->threads;
    if (progress) sequence.progress = progress_line(todo);
    frames_total = todo;
    const render::SequenceSummary summary =
        render::render_sequence(view, renderer, frame_indices, sequence);
    const int done = summary.frames_written;
    const long long bytes = summary.bytes_written;
    if (progress) std::fprintf(stderr, "\r%*s\r", 60, "");
    if (!o->quiet) {
      const double elapsed = summary.seconds;
      std::string part;
      if (!o->shard.empty()) {
        part += ", shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count);
      }
      if (o->skip_existing) part += ", skipped " + std::to_string(skipped) + " that existed";
      std::fprintf(stderr,
                   "kinema: wrote %d frame%s (%dx%d) to %s in %.1f s, %.1f frames/s, "
                   "%.1f KB/frame%s\n",
                   done, done == 1 ? "" : "s", clip.width, clip.height,
                   escape_for_terminal(o->output_pattern).c_str(), elapsed,
                   done / std::max(elapsed, 1e-9), double(bytes) / 1000.0 / std::max(done, 1),
                   part.c_str());
    }
  });
}

}  // namespace kinema::cli
