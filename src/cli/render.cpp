// kinema render: a skeleton and a motion to one image per frame, with no display.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "commands.h"
#include "interrupt.h"
#include "kinema/error.h"
#include "kinema/file.h"
#include "kinema/image.h"
#include "kinema/mocap.h"
#include "kinema/render/clip.h"
#include "kinema/render/sequence.h"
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

}  // namespace

void add_render_command(CLI::App& app) {
  struct Options {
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
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Render a motion to one image per frame (OpenGL in software, no display needed)");
  add_clip_arguments(*cmd, o->skeleton_path, o->motion_path);
  cmd->add_option(
         "-o,--output", o->output_pattern,
         "Output file pattern; %05d becomes the frame number (AMC's, or from 0 for BVH), the "
         "extension picks "
         "the format (.png, .jpg, .tif, .exr)")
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
  cmd->add_flag("--transparent", o->transparent, "Transparent background (RGBA output)");
  cmd->add_flag("--no-ground", o->no_ground, "Leave out the ground grid and the shadow");
  cmd->add_option("--png-level", o->png_level,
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

  cmd->callback([o] {
    // Every check that can fail comes before the first file is written.
    render::ClipOptions clip;
    parse_size("--size", o->size, clip.width, clip.height);
    clip.background = render::parse_color(o->background);
    Clip input = read_clip(o->skeleton_path, o->motion_path);
    const Skeleton& skeleton = input.skeleton;
    Motion& motion = input.motion;
    apply_input_rate(motion, o->warp);
    // A warp renders the retimed motion directly; --frames then counts its frames.
    if (o->warp.requested())
      motion = warp_motion(skeleton, motion, make_warp_curve(motion, o->warp));
    const FrameRange range = parse_frames(o->frames, motion);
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
    render::Renderer renderer;

    const bool progress = !o->quiet && ::isatty(STDERR_FILENO);
    const auto started = std::chrono::steady_clock::now();
    auto last_report = started;
    const auto seconds_since = [](auto t) {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    };
    render::SequenceOptions sequence;
    sequence.output_pattern = o->output_pattern;
    sequence.png_level = o->png_level;
    sequence.threads = o->threads;
    if (progress) {
      sequence.progress = [&](const render::SequenceProgress& now) {
        if (seconds_since(last_report) <= 0.25) return;
        last_report = std::chrono::steady_clock::now();
        const int done = now.frames_written;
        const double rate = done / std::max(seconds_since(started), 1e-9);
        std::fprintf(stderr, "\rkinema: frame %d/%d  %.1f frames/s  %s left   ", done, todo, rate,
                     rate > 0 ? clock((todo - done) / rate).c_str() : "?:??");
        std::fflush(stderr);
      };
    }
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
