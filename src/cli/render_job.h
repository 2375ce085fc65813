// One render job: a clip to one image per frame, or to one video file when the output's
// extension names one (.mp4, .mkv, .webm, .gif). `kinema render` runs one from its command
// line, `kinema batch` one per manifest line; both parse the options through
// add_render_options and run the job through run_render_job, so the two cannot drift apart.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kinema/frame_list.h"
#include "kinema/mocap.h"
#include "kinema/png.h"
#include "kinema/render/clip.h"
#include "kinema/render/renderer.h"
#include "kinema/render/sequence.h"
#include "kinema/render/video.h"
#include "kinema/shard.h"
#include "warp_options.h"

namespace kinema::cli {

// The options of one render, as given (text where the check needs the motion or the
// library): what a manifest line may set. The warp options live in a WarpOptions beside
// it, since CLI11 keeps them as options of one parse (see warp_choice).
struct RenderOptions {
  std::string skeleton_path, motion_path;
  std::string output_pattern = "out/frame_%05d.png";
  std::string size = "640x480";
  std::string frames;
  std::string camera = "follow";
  std::string view = "side";
  std::optional<double> azimuth, elevation, distance, bone_radius;
  double fov = render::CameraOptions{}.fov_deg;
  bool ortho = false;
  std::string background = render::to_hex(render::ClipOptions{}.background);
  std::string up;
  bool label = false, transparent = false, no_ground = false, skip_existing = false;
  std::string number = "frame";     // --number: what the %d field counts
  std::optional<int> start_number;  // --start-number, with --number index
  std::optional<int> png_level;     // default_png_level; frames only
  // Video output only: the video's frame rate (default_frames_per_second), quality, x264
  // preset.
  std::optional<double> fps_out;
  std::optional<int> crf;
  std::string preset;
};

// Adds the options of one render to `command` (-o,--output only `with_output`; not the
// SKELETON and MOTION arguments, nor the options of a whole run: --threads, -q, --shard).
void add_render_options(CLI::App& command, RenderOptions& options, WarpOptions& warp,
                        bool with_output);

// The options of a whole run rather than of one job, which `kinema render` and `kinema
// batch` both take: --threads, -q/--quiet, --gl, --shard, --shard-count. What a shard holds
// differs (render splits frames into blocks, batch deals out jobs in turn), so each command
// says it in `shard_help`.
struct RunOptions {
  // One encoder per core, beside llvmpipe's one rasteriser thread per core: on the CMU
  // walk at 640x480 (2 cores, shared and loaded) 2 encoders ran 1.22x today's single
  // writer thread (median of 5 interleaved runs), 1 encoder 1.07x; with LP_NUM_THREADS=1
  // 1.19x and 1.06x, with 0 1.07x and 1.01x (bench/RESULTS.md).
  int threads = render::usable_cpu_count();
  bool quiet = false;
  std::string shard, shard_count;
  std::string gl = "auto";
};
void add_run_options(CLI::App& command, RunOptions& options, const std::string& shard_help);

// --frames as written (kinema/frame_list.h), and --number, --start-number.
struct FrameSpec {
  FrameList list;
  // --number index: files numbered start_number, start_number + 1, ... in the list's order
  // (what ffmpeg's image2 reader expects), instead of by frame number.
  bool number_by_index = false;
  int start_number = 0;
};

// A render with every option checked that can be checked without reading a file.
struct RenderJob {
  std::string skeleton_path, motion_path, output_pattern;
  render::ClipOptions clip;
  FrameSpec frames;
  WarpChoice warp;
  int png_level = default_png_level;
  // With --skip-existing, a video whose file exists is not made again.
  bool skip_existing = false;
  // The video the output names, with its frame rate, quality and preset; the path is
  // output_pattern ("%%" read as "%"). None: frames.
  std::optional<render::VideoOptions> video;
};

// InputError naming the option (e.g. "--size 'abc': expected WIDTHxHEIGHT, e.g. 640x480"),
// also for options that do not go with the output (--png-level with a video, --fps-out with
// frames, an odd size for H.264).
RenderJob make_render_job(const RenderOptions& options, const WarpChoice& warp);

// The job's clip as it is rendered: read (ASF/AMC or BVH), at its input rate, warped when
// asked (--frames then counts the warped motion's frames).
Clip read_job_clip(const RenderJob& job);

// The frame numbers --frames names of `motion`, in order. UsageError naming --frames when
// the list reaches outside the motion or names a frame twice.
std::vector<int> resolve_frames(const FrameSpec& spec, const Motion& motion);
// The number in the file name of the frame at `position` of the resolved list.
inline int file_number(const FrameSpec& spec, const std::vector<int>& frames,
                       std::size_t position) {
  return spec.number_by_index ? spec.start_number + int(position) : frames[position];
}

// The checks on the output pattern, given the frame number of the first file and how many
// files it names: a %d field for more than one, a format kinema writes, alpha with
// --transparent. InputError otherwise.
void check_output_pattern(const std::string& pattern, int first_frame_number, int file_count,
                          bool transparent);

// The shard that --shard (and --shard-count) name; the whole run without --shard.
// InputError naming the option.
Shard resolve_shard(const std::string& text, const std::string& count_text);

struct JobRun {
  render::GlBackend gl = render::GlBackend::automatic;  // for the renderer made on first use
  Shard shard;                                          // of the job's frames
  int threads = 1;                                      // encoder and writer threads
  // Called once the frames to render are known (before the first is rendered).
  std::function<void(int frames_to_render)> started;
  std::function<void(const render::SequenceProgress&)> progress;  // see SequenceOptions
};

struct JobSummary {
  int frames_to_render = 0;  // this shard's frames, less those skipped
  int skipped = 0;           // with --skip-existing: frames whose file was there (a video: 1)
  int frames_written = 0;
  long long bytes_written = 0;
  double seconds = 0.0;  // rendering and writing, not reading and analysing the clip
};

// Reads the clip, checks what needs the motion (--frames, the output pattern), works out
// the view and renders the shard's frames with render_sequence; or, for a video, the motion
// from --frames resampled to its frame rate with render_video (a video is one file, so
// run.shard must be the whole run). `renderer` is made on first
// use and kept, so that a caller running many jobs pays for one OpenGL context. InputError
// on bad input or a failed write; nothing is written before every check has passed.
JobSummary run_render_job(const RenderJob& job, std::unique_ptr<render::Renderer>& renderer,
                          const JobRun& run);

// "1:05": seconds as minutes and seconds, for progress lines.
std::string clock_text(double seconds);

}  // namespace kinema::cli
