#include "render_job.h"

#include <cstdio>
#include <filesystem>
#include <system_error>
#include <vector>

#include "kinema/error.h"
#include "kinema/file.h"
#include "kinema/image.h"
#include "kinema/text.h"
#include "kinema/timewarp.h"
#include "size_option.h"
#include "validators.h"

namespace kinema::cli {
namespace {

InputError bad_frames(const std::string& text, const std::string& why) {
  return InputError("--frames " + quote(text) + ": " + why);
}

// "A:B", "A:B:STEP", "A" (one frame), "A:" or ":B" (to the end, from the start).
FrameSpec parse_frame_spec(const std::string& text) {
  FrameSpec spec;
  spec.text = text;
  // Wider than the frame numbers, so that a number beyond them is outside the motion.
  const auto number = [&](const std::string& part) -> std::optional<long long> {
    if (part.empty()) return std::nullopt;
    long long value = 0;
    if (!parse_number(part, value))
      throw bad_frames(text, "expected A:B or A:B:STEP with frame numbers");
    return value;
  };
  if (text.empty()) return spec;
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) {
    spec.first = spec.last = number(text);
  } else {
    const std::size_t second = text.find(':', colon + 1);
    spec.first = number(text.substr(0, colon));
    spec.last = number(text.substr(
        colon + 1, second == std::string::npos ? std::string::npos : second - colon - 1));
    if (second != std::string::npos) spec.step = number(text.substr(second + 1)).value_or(1);
  }
  if (spec.step < 1) throw bad_frames(text, "the step must be at least 1");
  return spec;
}

}  // namespace

FrameRange resolve_frames(const FrameSpec& spec, const Motion& motion) {
  const int first = motion.first_frame, last = motion.frame_number(motion.frame_count() - 1);
  const FrameRange range{spec.first.value_or(first), spec.last.value_or(last), spec.step};
  if (range.first > range.last) throw bad_frames(spec.text, "the first frame is after the last");
  if (range.first < first || range.last > last) {
    throw bad_frames(spec.text, "outside the motion, which has frames " + std::to_string(first) +
                                    " to " + std::to_string(last));
  }
  return range;
}

void add_render_options(CLI::App& cmd, RenderOptions& o, WarpOptions& warp, bool with_output) {
  if (with_output) {
    cmd.add_option("-o,--output", o.output_pattern,
                   "Output file pattern; %05d becomes the frame number (AMC's, or from 0 for "
                   "BVH), the extension picks the format (.png, .jpg, .tif, .exr). A name "
                   "ending in .mp4, .mkv (H.264), .webm (VP9) or .gif writes one video file "
                   "instead (no %d field; kinema render only)")
        ->capture_default_str();
  }
  cmd.add_option("--size", o.size, "Image size WIDTHxHEIGHT, each 1 to 16384")
      ->capture_default_str();
  cmd.add_option("--frames", o.frames,
                 "Frame numbers A:B[:STEP] (AMC's, or from 0 for BVH), inclusive, of the warped "
                 "motion when warping (default: every frame)");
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
                 "PNG compression: 0 stores (fastest, largest), 1 is fast (the default), 9 the "
                 "smallest files")
      ->check(CLI::Range(min_png_level, max_png_level))
      ->capture_default_str();
  cmd.add_flag("--skip-existing", o.skip_existing,
               "Leave out frames whose file exists (files are renamed into place whole), so "
               "a re-run resumes");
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
  job.frames = parse_frame_spec(o.frames);
  job.warp = warp;
  // The pins' form needs no motion: a typing error fails before any clip is read.
  if (warp.kind == WarpChoice::Kind::map) parse_warp_pins(warp.map);
  job.png_level = o.png_level;
  job.skip_existing = o.skip_existing;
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

Clip read_job_clip(const RenderJob& job) {
  Clip clip = read_clip(job.skeleton_path, job.motion_path);
  apply_input_rate(clip.motion, job.warp);
  if (job.warp.requested())
    clip.motion = warp_motion(clip.skeleton, clip.motion, make_warp_curve(clip.motion, job.warp));
  return clip;
}

JobSummary run_render_job(const RenderJob& job, std::unique_ptr<render::Renderer>& renderer,
                          const JobRun& run) {
  // Every check that can fail comes before the first file is written.
  const Clip input = read_job_clip(job);
  const Skeleton& skeleton = input.skeleton;
  const Motion& motion = input.motion;
  const FrameRange range = resolve_frames(job.frames, motion);
  const int total = int((range.last - range.first) / range.step + 1);  // within the motion
  check_output_pattern(job.output_pattern, int(range.first), total, job.clip.transparent);

  // This process's frames: its shard's block of the run, less the files already there
  // with --skip-existing. The view below still sees the whole motion (framing, floor and
  // camera path come from all of it), so every shard's files match a single run's.
  const ShardBlock block = shard_block(run.shard, total);
  std::vector<int> frame_indices;
  JobSummary summary;
  for (int k = block.begin; k < block.end; ++k) {  // counted: a large step cannot overflow
    const int number = int(range.first + k * range.step);
    // Only a regular file is a frame kinema wrote (a symlink there would be replaced); what
    // cannot be looked at counts as missing, and rendering it then reports the problem.
    std::error_code unreadable;
    if (job.skip_existing && std::filesystem::is_regular_file(std::filesystem::symlink_status(
                                 format_frame_path(job.output_pattern, number), unreadable))) {
      ++summary.skipped;
    } else {
      frame_indices.push_back(number - motion.first_frame);
    }
  }
  summary.frames_to_render = int(frame_indices.size());

  const std::string first_path = format_frame_path(job.output_pattern, int(range.first));
  ensure_writable_directory(std::filesystem::path(first_path).parent_path().string());
  const render::ClipView view = render::ClipView::analyse(skeleton, motion, job.clip);
  if (!renderer) renderer = std::make_unique<render::Renderer>(run.gl);

  render::SequenceOptions sequence;
  sequence.output_pattern = job.output_pattern;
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
