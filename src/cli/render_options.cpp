#include "render_options.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "commands.h"
#include "gl_option.h"
#include "kinema/base/error.h"
#include "kinema/base/text.h"
#include "kinema/base/workers.h"
#include "size_option.h"
#include "usage.h"
#include "validators.h"

namespace kinema::cli {
namespace {

// The output, the image size and which frames go to which files.
void add_output_options(CLI::App& cmd, RenderOptions& o, bool with_output) {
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
}

// Where the camera is and what it shows.
void add_camera_options(CLI::App& cmd, RenderOptions& o) {
  cmd.add_option("--camera", o.camera,
                 "follow: tracks the root, smoothed; fixed: frames the whole motion once")
      ->check(CLI::IsMember({"follow", "fixed"}))
      ->capture_default_str();
  cmd.add_option("--view", o.view,
                 "Where the camera looks from, relative to the way the figure faces (its hips' "
                 "and shoulders' left-right axis, over the clip; without joints named left and "
                 "right, its travel): side (three-quarters from the front of its left side), "
                 "front (ahead of it: you see its face), top (from straight above, the way it "
                 "faces to the right, its left side up). A figure facing no way counts as "
                 "facing +Z (Y-up data), as CMU's rest pose does")
      ->check(CLI::IsMember({"side", "front", "top"}))
      ->capture_default_str();
  cmd.add_option("--azimuth", o.azimuth,
                 "Camera angle around the up axis in degrees; 0 looks from +Z for Y-up data "
                 "(default: the --view's)")
      ->check(number_in());
  cmd.add_option("--elevation", o.elevation,
                 "Camera angle above the ground in degrees, -90 (from below) to 90 (from above)")
      ->check(number_in(render::CameraOptions::min_elevation_deg,
                        render::CameraOptions::max_elevation_deg))
      ->default_str(CLI::detail::to_string(render::CameraOptions::default_elevation_deg) +
                    "; 90 with --view top");
  cmd.add_option("--distance", o.distance,
                 "Camera distance from its target in length units (default: fit the figure)")
      ->check(positive_number());
  add_look_at_option(cmd, o.look_at);
  cmd.add_option("--fov", o.fov, "Vertical field of view in degrees")
      ->check(number_in(render::CameraOptions::min_fov_deg, render::CameraOptions::max_fov_deg))
      ->capture_default_str();
  cmd.add_flag("--ortho", o.ortho,
               "Orthographic projection: parallel rays, sizes independent of depth, the view "
               "fitted to the figure (--fov then only places the eye)");
}

// The look around the figure, and the figure's size and up axis.
void add_look_options(CLI::App& cmd, RenderOptions& o) {
  cmd.add_option("--background", o.background, "Background colour: #rrggbb, #rgb or a name")
      ->check(colour())
      ->capture_default_str();
  cmd.add_option("--bone-radius", o.bone_radius,
                 "Bone radius in length units (default: 2.2% of the figure's height)")
      ->check(positive_number());
  cmd.add_option("--up", o.up, "Up axis of the data (default: detected; Y for CMU)")
      ->check(CLI::IsMember({"x", "y", "z"}));
}

// What the picture holds besides the figure.
void add_picture_flags(CLI::App& cmd, RenderOptions& o) {
  cmd.add_option(
         "--trail", o.trail,
         "Joints that leave a fading line of their last --trail-seconds, each in the "
         "colour of its side (names as `kinema info` lists them), or 'root': the "
         "root's path on the ground, e.g. root,lwrist,rwrist (CMU). With several motions, "
         "each motion's in its colours; with --still, the whole path from the first pose to "
         "the last")
      ->type_name("root|JOINT,...");
  cmd.add_option("--trail-seconds", o.trail_seconds, "How much of the past a --trail shows")
      ->check(positive_number())
      ->capture_default_str();
  cmd.add_flag("--label", o.label, "Burn the frame number and time into a corner");
  cmd.add_flag("--transparent", o.transparent,
               "Transparent background (RGBA). Composited over the --background colour, a\n"
               "frame gives back the opaque render exactly (PNG, TIFF: straight alpha;\n"
               "EXR: premultiplied linear), so choose the colour you will put it over");
  cmd.add_flag("--no-ground", o.no_ground, "Leave out the ground grid and the shadow");
}

// How frames are written.
void add_frame_file_options(CLI::App& cmd, RenderOptions& o) {
  cmd.add_option("--png-level", o.png_level,
                 "PNG compression: 0 stores (fastest, largest), " +
                     std::to_string(default_png_level) +
                     " is fast (the default), 9 the smallest files")
      ->check(CLI::Range(min_png_level, max_png_level));
  cmd.add_flag("--skip-existing", o.skip_existing,
               "Leave out frames whose file exists (files are renamed into place whole), so "
               "a re-run resumes (a video: leave it out if its file exists)");
}

// The options of a video output, in a group of their own.
void add_video_options(CLI::App& cmd, RenderOptions& o) {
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
  video
      ->add_option("--audio", o.audio,
                   "A sound file to mux into the video (any that FFmpeg reads: WAV, FLAC, MP3, "
                   "Ogg, ...; AAC in .mp4 and .mkv, Opus in .webm), heard from the first frame "
                   "and cut or padded with silence to the video's length. With several "
                   "motions, once per motion in their order (fewer is fine: the first's only)")
      ->type_name("FILE")
      ->allow_extra_args(false);  // one file each time: the motions may follow
  video
      ->add_option("--audio-offset", o.audio_offset,
                   "Seconds to shift the audio by: positive, it starts that much later "
                   "(silence first); negative, its first seconds are left out. Once for every "
                   "--audio, or once per --audio")
      ->type_name("S")
      ->allow_extra_args(false)
      ->check(number_in());
  video
      ->add_option("--audio-channels", o.audio_channels,
                   "With several --audio: mix sums them into one track; split puts the first "
                   "motion's on the left channel and the second's on the right (a dyadic "
                   "conversation: main agent and interlocutor)")
      ->check(CLI::IsMember({"mix", "split"}))
      ->capture_default_str();
}

// The --audio files with their --audio-offset (one for all, or one each).
std::vector<render::AudioInput> audio_inputs(const RenderOptions& o) {
  if (o.audio.empty() && !o.audio_offset.empty())
    throw UsageError("--audio-offset shifts the --audio: give --audio FILE");
  if (o.audio_offset.size() > 1 && o.audio_offset.size() != o.audio.size())
    throw UsageError("--audio-offset: " + counted(long(o.audio_offset.size()), "offset") + " for " +
                     counted(long(o.audio.size()), "--audio file") +
                     " (give one for all, or one each)");
  std::vector<render::AudioInput> inputs;
  for (std::size_t k = 0; k < o.audio.size(); ++k) {
    const double offset = o.audio_offset.empty()       ? 0.0
                          : o.audio_offset.size() == 1 ? o.audio_offset[0]
                                                       : o.audio_offset[k];
    inputs.push_back({o.audio[k], offset});
  }
  return inputs;
}
}  // namespace

void add_render_options(CLI::App& cmd, RenderOptions& o, WarpOptions& warp, bool with_output) {
  add_output_options(cmd, o, with_output);
  add_camera_options(cmd, o);
  add_look_options(cmd, o);
  add_bvh_translation_option(cmd, o.bvh_translation);
  add_chain_options(cmd, o.chain);
  add_warp_options(cmd, warp, /*required=*/false);
  add_picture_flags(cmd, o);
  add_frame_file_options(cmd, o);
  add_video_options(cmd, o);
}

void add_look_at_option(CLI::App& cmd, std::string& joint) {
  cmd.add_option("--look-at", joint,
                 "Aim the camera at this joint (a name `kinema info` lists) instead of the "
                 "figure's centre; with --distance, a close look (the face: --look-at Head "
                 "--distance 40)")
      ->type_name("JOINT");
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
  cmd.add_option("--jobs", o.jobs,
                 "Worker processes, each with its own OpenGL context and encoders and its "
                 "shard of the run, which write the files one process writes; 'auto': one per "
                 "CPU this process may use (a video from render is one process)")
      ->type_name("N|auto")
      ->capture_default_str();
  cmd.add_option("--shard-count", o.shard_count,
                 "The number of shards for --shard auto in a Kubernetes Indexed Job (its "
                 "completions)")
      ->type_name("N")
      ->check([](const std::string& text) { return text.empty() ? "is empty" : ""; });
}

render::RenderJob make_render_job(const RenderOptions& o, const WarpRequest& warp) {
  render::RenderJob job;
  job.skeleton_path = o.skeleton_path;
  job.motion_path = o.motion_path;
  job.output_pattern = o.output_pattern;
  render::ClipOptions& clip = job.clip;
  parse_size("--size", o.size, clip.width, clip.height);
  clip.background = render::parse_color(o.background);
  // CLI11 checked both names (IsMember): what is not one is a programming error here.
  clip.camera.mode = render::camera_mode_from_name(o.camera).value();
  clip.camera.view = render::camera_view_from_name(o.view).value();
  clip.camera.azimuth_deg = o.azimuth;
  clip.camera.elevation_deg = o.elevation;
  clip.camera.distance = o.distance;
  clip.camera.fov_deg = o.fov;
  clip.camera.orthographic = o.ortho;
  clip.camera.look_at = o.look_at;
  if (o.bone_radius) clip.figure.bone_radius = *o.bone_radius;
  if (!o.up.empty()) clip.up = Axis(o.up[0] - 'x');
  clip.label = o.label;
  if (!o.trail.empty()) clip.trail = split_commas(o.trail);
  clip.trail_seconds = o.trail_seconds;
  clip.transparent = o.transparent;
  clip.ground = !o.no_ground;
  job.frames.number_by_index = o.number == "index";
  if (o.start_number && !job.frames.number_by_index)
    throw UsageError("--start-number goes with --number index");
  job.frames.start_number = o.start_number.value_or(0);
  job.warp = warp;
  job.reading = motion_reading;
  job.reading.bvh_translation = o.bvh_translation;
  job.chain = o.chain;
  job.png_level = o.png_level;
  job.skip_existing = o.skip_existing;
  job.fps_out = o.fps_out;
  job.crf = o.crf;
  job.preset = o.preset;
  job.audio = audio_inputs(o);
  job.audio_channels = render::audio_channels_from_name(o.audio_channels).value();
  try {
    job.frames.list = parse_frame_list(o.frames);
  } catch (const InputError& e) {
    throw UsageError(std::string("--frames: ") + e.what());
  }
  try {
    job.validate();
  } catch (const InputError& e) {
    rethrow_naming_option(e);
  }
  return job;
}

std::string message_naming_option(const InputError& error) {
  struct Flag {
    const char* subject;
    const char* option;
  };
  static constexpr Flag flags[] = {{"frames", "--frames"},
                                   {"png_level", "--png-level"},
                                   {"number", "--number"},
                                   {"preset", "--preset"},
                                   {"crf", "--crf"},
                                   {"fps_out", "--fps-out"},
                                   {"audio", "--audio"},
                                   {"audio_offset", "--audio-offset"},
                                   {"audio_channels", "--audio-channels"},
                                   {"size", "--size"},
                                   {"transparent", "--transparent"},
                                   {"shard", "--shard"},
                                   {"fps_after", "--fps-after"},
                                   {"columns", "--columns"},
                                   {"cell", "--cell"},
                                   {"distance", "--distance"},
                                   {"bone_radius", "--bone-radius"},
                                   {"look_at", "--look-at"},
                                   {"fail", "--fail"},
                                   {"failpercent", "--failpercent"},
                                   {"hardfail", "--hardfail"},
                                   {"warn", "--warn"},
                                   {"warnpercent", "--warnpercent"},
                                   {"hardwarn", "--hardwarn"},
                                   {"output", "-o/--output"},
                                   {"junit", "--junit"},
                                   {"html", "--html"},
                                   {"update", "--update"},
                                   {"allow_new", "--allow-new"},
                                   {"threads", "--threads"},
                                   {"offset", "--offset"},
                                   {"poses", "--poses"},
                                   {"every", "--every"},
                                   {"trail", "--trail"},
                                   {"trail_seconds", "--trail-seconds"},
                                   {"motions", "MOTION"},

                                   {"joints", "--joints"},
                                   {"window", "--window"},
                                   {"max_speed", "--max-speed"},
                                   {"smoothing", "--smoothing"},
                                   {"velocity_weight", "--velocity-weight"},
                                   {"map_file", "--map-file"},
                                   {"align", "--align"}};
  for (const Flag& flag : flags)
    if (error.subject() == flag.subject) return std::string(flag.option) + ": " + error.what();
  return error.what();
}

void rethrow_naming_option(const InputError& error) {
  if (error.subject().empty()) throw;
  const std::string message = message_naming_option(error);
  if (message == error.what()) throw;
  throw UsageError(message);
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

std::string clock_text(double seconds) {
  const int s = int(seconds + 0.5);
  char text[32];
  std::snprintf(text, sizeof text, "%d:%02d", s / 60, s % 60);
  return text;
}

}  // namespace kinema::cli

namespace kinema::cli {

bool take_worker_assignment(RunOptions& options) {
  std::optional<WorkerAssignment> worker;
  try {
    worker = worker_assignment();
  } catch (const InputError& e) {
    throw UsageError(std::string(worker_variable) + ": " + e.what());
  }
  if (!worker) return false;
  options.shard = std::to_string(worker->shard.index) + "/" + std::to_string(worker->shard.count);
  options.shard_count.clear();
  options.threads = worker->threads;
  options.quiet = true;
  options.jobs = "1";
  return true;
}

int resolve_jobs(const RunOptions& options) {
  try {
    return parse_jobs(options.jobs, usable_cpu_count());
  } catch (const InputError& e) {
    throw UsageError(std::string("--jobs: ") + e.what());
  }
}

WorkersRun run_as_workers(const RunOptions& options, WorkerSplit split, int jobs,
                          const std::function<void(const WorkerProgress&)>& progress) {
  WorkerRun run;
  run.arguments = program_arguments;
  run.shard = resolve_shard(options.shard, options.shard_count);
  run.split = split;
  run.workers = jobs;
  run.cpus = usable_cpu_count();
  run.progress = progress;
  const bool terminal = ::isatty(STDERR_FILENO);
  // A worker's line as it comes, over the progress line (which the next report draws again).
  run.line = [&](const std::string& line, bool always) {
    if (!always && options.quiet) return;
    if (terminal) std::fprintf(stderr, "\r%*s\r", 72, "");
    std::fprintf(stderr, "%s\n", line.c_str());
  };
  const auto started = std::chrono::steady_clock::now();
  const WorkersResult result = run_workers(run);
  const double seconds = seconds_since(started);
  // The progress line the callback may have drawn ends before the workers' messages.
  if (progress && !options.quiet && terminal) std::fprintf(stderr, "\r%*s\r", 72, "");
  // The workers escaped their own lines; several say the same (a warning on the clip).
  for (const std::string& line : result.messages) std::fprintf(stderr, "%s\n", line.c_str());
  for (const std::string& failure : result.failures)
    std::fprintf(stderr, "kinema: --jobs %d: %s\n", jobs, escape_for_terminal(failure).c_str());
  if (result.status == 1 && !result.failures.empty()) {
    std::fprintf(stderr,
                 "kinema: stopped the other workers and removed their temporary files; the "
                 "files written are whole: the same command with --skip-existing resumes\n");
  }
  exit_status = std::max(exit_status, result.status);
  return {result.status, !result.failures.empty(), result.done, seconds};
}

}  // namespace kinema::cli
