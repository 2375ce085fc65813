// The options of one render as the command line and a manifest line give them, turned into
// the library's render job (kinema/render/render_job.h). `kinema render` takes one from its
// command line, `kinema batch` one per manifest line; both declare the options through
// add_render_options and make the job through make_render_job, so the two cannot drift
// apart.
#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <optional>
#include <string>

#include "kinema/base/cpu.h"
#include "kinema/base/shard.h"
#include "kinema/base/workers.h"
#include "kinema/render/render_job.h"
#include "kinema/render/scene_job.h"
#include "warp_options.h"

namespace kinema::cli {

// The options of one render, as given (text where the check needs the motion or the
// library): what a manifest line may set. The warp options live in a WarpOptions beside
// it, since CLI11 keeps them as options of one parse (see warp_choice).
struct RenderOptions {
  std::string skeleton_path, motion_path;
  std::string output_pattern = render::RenderJob{}.output_pattern;
  std::string size = std::to_string(render::ClipOptions{}.width) + "x" +
                     std::to_string(render::ClipOptions{}.height);
  std::string frames;
  std::string camera = render::to_string(render::CameraOptions{}.mode);
  std::string view = render::to_string(render::CameraOptions{}.view);
  std::string look_at;  // --look-at JOINT
  std::optional<double> azimuth, elevation, distance, bone_radius;
  double fov = render::CameraOptions{}.fov_deg;
  bool ortho = false;
  std::string background = render::to_hex(render::ClipOptions{}.background);
  std::string up;
  bool label = false, transparent = false, no_ground = false, skip_existing = false;
  std::string trail;  // --trail root,JOINT,...
  double trail_seconds = render::ClipOptions{}.trail_seconds;
  std::string number = "frame";     // --number: what the %d field counts
  std::optional<int> start_number;  // --start-number, with --number index
  std::optional<int> png_level;     // default_png_level; frames only
  // Video output only: the video's frame rate (default_frames_per_second), quality, x264
  // preset.
  std::optional<double> fps_out;
  std::optional<int> crf;
  std::string preset;
  // Video output only: sound files, one per motion (--audio), their offsets in seconds
  // (--audio-offset: one for all, or one each) and their placement (--audio-channels).
  std::vector<std::string> audio;
  std::vector<double> audio_offset;
  std::string audio_channels = render::to_string(render::RenderJob{}.audio_channels);
  BvhTranslation bvh_translation = MotionReadOptions{}.bvh_translation;
  ChainOptions chain;  // of joint positions
};

// Adds the options of one render to `command` (-o,--output only `with_output`; not the
// SKELETON and MOTION arguments, nor the options of a whole run: --threads, -q, --shard).
void add_render_options(CLI::App& command, RenderOptions& options, WarpOptions& warp,
                        bool with_output);

// --look-at JOINT, which render, batch and strip take.
void add_look_at_option(CLI::App& command, std::string& joint);

// The options of a whole run rather than of one job, which `kinema render` and `kinema
// batch` both take: --threads, -q/--quiet, --gl, --shard, --shard-count. What a shard holds
// differs (render splits frames into blocks, batch deals out jobs in turn), so each command
// says it in `shard_help`.
struct RunOptions {
  // One encoder per core, beside llvmpipe's one rasteriser thread per core
  // (bench/RESULTS.md, "Encoder threads").
  int threads = usable_cpu_count();
  bool quiet = false;
  std::string shard, shard_count;
  std::string gl = "auto";
  // --jobs: worker processes (kinema/base/workers.h); a number or "auto".
  std::string jobs = default_jobs;
  static constexpr const char* default_jobs = "1";
};
void add_run_options(CLI::App& command, RunOptions& options, const std::string& shard_help);

// When this process is a worker of another's --jobs run: sets its shard and threads in
// `options` (and makes it quiet) and returns true; false otherwise.
bool take_worker_assignment(RunOptions& options);

// The number of workers --jobs asks for (1 in a worker). UsageError naming the option.
int resolve_jobs(const RunOptions& options);

// Runs this command as `jobs` workers, each with its shard of the run (frames in blocks,
// batch jobs in turn), and sets exit_status from theirs: 0, 1 when one died or its jobs
// failed (with a message naming it), 2 when they failed on bad input. `progress` gets the
// sum of the workers' reports as they come. Returns that sum at the end and the seconds
// the workers took.
// Seconds from `t` to now, for summaries and progress lines.
inline double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

struct WorkersRun {
  int status = 0;
  bool stopped = false;  // a worker failed and the others were stopped
  WorkerProgress done;
  double seconds = 0.0;
};
WorkersRun run_as_workers(const RunOptions& options, WorkerSplit split, int jobs,
                          const std::function<void(const WorkerProgress&)>& progress = {});

// The job `options` and `warp` describe, with every option checked that can be checked
// without reading a file. UsageError or InputError naming the option (e.g. "--size 'abc':
// expected WIDTHxHEIGHT, e.g. 640x480"), also for options that do not go with the output.
render::RenderJob make_render_job(const RenderOptions& options, const WarpRequest& warp);

// `kinema render` with several motions: the files after the first motion's, and how they
// are laid out (scene_view.h).
struct SceneChoice {
  std::vector<std::string> more;  // the MORE... arguments
  std::string layout = render::to_string(render::SceneOptions{}.layout);
  int columns = 0;
  double offset = 0.0;
  bool align_end = false;
  std::string names;  // --names "a,b,c"
};
// The MORE... arguments only `with_more` (render; not a manifest line, whose motions are a
// column).
void add_scene_options(CLI::App& command, SceneChoice& choice, bool with_more = true);

// "a,b,c" as {"a", "b", "c"}: --names and --trail.
std::vector<std::string> split_commas(const std::string& text);

// The motions a list of files names, in order: a BVH file or joint positions alone, an AMC
// with the nearest ASF before it. UsageError for an AMC with no ASF before it and for an
// ASF with no AMC after it.
std::vector<render::SceneInput> pair_motion_files(const std::vector<std::string>& files);

// The scene job of `kinema render SKELETON [MOTION] [MORE...]` when the files name more than
// one motion (`job` gives the output and the style); none for one motion, which renders as
// a RenderJob.
std::optional<render::SceneJob> make_scene_job(const std::string& skeleton,
                                               const std::string& motion, const SceneChoice& choice,
                                               const render::RenderJob& job);

// The scene job of the motions `files` name (pair_motion_files), checked.
render::SceneJob make_scene_job(const std::vector<std::string>& files, const SceneChoice& choice,
                                const render::RenderJob& job);

// The library's error with the option that fixes it, from its subject (kinema/base/error.h):
// "--frames: ...", or its own words when no option fixes it. rethrow_naming_option throws
// that as a UsageError, or rethrows the error as it is (so: call it in a catch block).
std::string message_naming_option(const InputError& error);
[[noreturn]] void rethrow_naming_option(const InputError& error);

// The shard that --shard (and --shard-count) name; the whole run without --shard.
// UsageError naming the option.
Shard resolve_shard(const std::string& text, const std::string& count_text);

// "1:05": seconds as minutes and seconds, for progress lines.
std::string clock_text(double seconds);

}  // namespace kinema::cli
