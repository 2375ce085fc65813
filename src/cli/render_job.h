// One render job: a clip to one image per frame. `kinema render` runs one from its command
// line, `kinema batch` one per manifest line; both parse the options through
// add_render_options and run the job through run_render_job, so the two cannot drift apart.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "kinema/mocap.h"
#include "kinema/png.h"
#include "kinema/render/clip.h"
#include "kinema/render/renderer.h"
#include "kinema/render/sequence.h"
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
  int png_level = default_png_level;
};

// Adds the options of one render to `command` (-o,--output only `with_output`; not the
// SKELETON and MOTION arguments, nor the options of a whole run: --threads, -q, --shard).
void add_render_options(CLI::App& command, RenderOptions& options, WarpOptions& warp,
                        bool with_output);

// --frames as written: A:B, A:B:STEP, A, A:, :B; the ends default to the motion's.
struct FrameSpec {
  std::string text;
  std::optional<long long> first, last;  // AMC frame numbers, inclusive
  long long step = 1;
};

// A render with every option checked that can be checked without reading a file.
struct RenderJob {
  std::string skeleton_path, motion_path, output_pattern;
  render::ClipOptions clip;
  FrameSpec frames;
  WarpChoice warp;
  int png_level = default_png_level;
  bool skip_existing = false;
};

// InputError naming the option (e.g. "--size 'abc': expected WIDTHxHEIGHT, e.g. 640x480").
RenderJob make_render_job(const RenderOptions& options, const WarpChoice& warp);

// The job's clip as it is rendered: read (ASF/AMC or BVH), at its input rate, warped when
// asked (--frames then counts the warped motion's frames).
Clip read_job_clip(const RenderJob& job);

struct FrameRange {
  long long first = 0, last = 0, step = 1;  // frame numbers, inclusive
};
// --frames against the motion: InputError when outside it.
FrameRange resolve_frames(const FrameSpec& spec, const Motion& motion);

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
  int skipped = 0;           // with --skip-existing: frames whose file was there
  int frames_written = 0;
  long long bytes_written = 0;
  double seconds = 0.0;  // rendering and writing, not reading and analysing the clip
};

// Reads the clip, checks what needs the motion (--frames, the output pattern), works out
// the view and renders the shard's frames with render_sequence. `renderer` is made on first
// use and kept, so that a caller running many jobs pays for one OpenGL context. InputError
// on bad input or a failed write; nothing is written before every check has passed.
JobSummary run_render_job(const RenderJob& job, std::unique_ptr<render::Renderer>& renderer,
                          const JobRun& run);

// "1:05": seconds as minutes and seconds, for progress lines.
std::string clock_text(double seconds);

}  // namespace kinema::cli
