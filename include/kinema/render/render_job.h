// The render job: a clip to one image per frame, or to one video file when the output's
// extension names one (.mp4, .mkv, .webm, .gif). `kinema render` runs one from its command
// line, `kinema batch` one per manifest line, the Python module one per call: each fills in
// a RenderJob, calls validate() and run(). What the job decides has one owner here: which
// frames, which file each is written to, trimming and resampling for video, the shard's
// block, skipping existing files.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kinema/base/frame_list.h"
#include "kinema/base/shard.h"
#include "kinema/image/png.h"
#include "kinema/mocap/io/clip_jobs.h"
#include "kinema/mocap/io/read_clip.h"
#include "kinema/mocap/timewarp.h"
#include "kinema/render/clip_view.h"
#include "kinema/render/renderer.h"
#include "kinema/render/sequence.h"
#include "kinema/render/video.h"

namespace kinema::render {

// Which frames are rendered, and the number in each one's file name.
struct FrameSpec {
  FrameList list;  // empty: every frame (kinema/base/frame_list.h)
  // Files numbered start_number, start_number + 1, ... in the list's order (what ffmpeg's
  // image2 reader expects), instead of by frame number.
  bool number_by_index = false;
  int start_number = 0;

  // The frame numbers the list names of `motion`, in order. InputError (subject "frames")
  // when the list reaches outside the motion or names a frame twice.
  std::vector<int> resolve(const Motion& motion) const;
  // The number in the file name of the frame at `position` of the resolved list.
  int file_number(const std::vector<int>& frames, std::size_t position) const {
    return number_by_index ? start_number + int(position) : frames[position];
  }
};

// Where the run is and what it costs; the caller prints it.
struct JobRun {
  GlBackend gl = GlBackend::automatic;  // for the renderer made on first use
  Shard shard;                          // of the job's frames; a video must be the whole run
  int threads = 1;                      // encoder and writer threads
  // Called once the frames to render are known (before the first is rendered).
  std::function<void(int frames_to_render)> started;
  std::function<void(const SequenceProgress&)> progress;  // see SequenceOptions
  // Warnings of lenient reading ("path:line: ..."), one call each.
  std::function<void(const std::string&)> warn;
};

struct JobSummary {
  int frames_to_render = 0;  // this shard's frames, less those skipped
  int skipped = 0;           // with skip_existing: frames whose file was there (a video: 1)
  int frames_written = 0;
  long long bytes_written = 0;
  double seconds = 0.0;  // rendering and writing, not reading and analysing the clip
};

struct RenderJob {
  std::string skeleton_path, motion_path;  // as read_clip takes them
  // The clip itself, when the caller holds it in memory (the Python module; kinema batch,
  // which reads a still's clip to check its frames): used instead of reading the two paths,
  // and warped as a clip read from them would be.
  std::shared_ptr<const Clip> source;
  std::string output_pattern = "out/frame_%05d.png";
  ClipOptions clip;
  FrameSpec frames;
  WarpRequest warp;
  MotionReadOptions reading;  // lenient reading
  ChainOptions chain;         // for joint positions (read_positions.h)
  // With skip_existing, frames (a video) whose file exists are not made again.
  bool skip_existing = false;
  std::optional<int> png_level;  // frames only; default_png_level
  // Video output only (the output names a video): its frame rate (default_frames_per_second
  // of the format), quality and x264 preset.
  std::optional<double> fps_out;
  std::optional<int> crf;
  std::string preset;
  // The video's audio (video.h): one input per motion, in the motions' order (here one).
  std::vector<AudioInput> audio;
  AudioChannels audio_channels = AudioChannels::mix;

  // Every check that needs no file: InputError with the subject of what is wrong ("frames",
  // "start_number", "warp", "png_level", "fps_out", "crf", "preset", "size", "transparent",
  // "output", "audio", "audio_offset", "audio_channels"), in the library's words.
  void validate() const;
  // The video the output names, checked; none for frames.
  std::optional<VideoOptions> video() const;
  // The clip as it is rendered: the source, or read at its input rate, warped when asked
  // (frames then count the warped motion's frames).
  Clip read_clip(const JobRun& run = {}) const;
  // How read_clip reads the two paths: the input rate, reading and chain options.
  ReadOptions read_options() const;
  // Validates, reads the clip, checks what needs the motion (frames, the output pattern),
  // works out the view and renders the shard's frames; for a video, the motion's frames
  // resampled to its rate into one file. `renderer` is made on first use and kept, so that
  // a caller running many jobs pays for one OpenGL context. InputError on bad input or a
  // failed write; nothing is written before every check has passed.
  JobSummary run(std::unique_ptr<Renderer>& renderer, const JobRun& run) const;
};

// The parts of RenderJob::run that a job of several motions (scene_job.h) runs alike, one
// owner each. plan_frames: of the frames `resolved` (frame numbers; a frame's index is its
// number less `first_frame`), this shard's block less the files there with skip_existing,
// each with its file number; checks the output pattern and makes its directory.
struct FramePlan {
  std::vector<int> frame_indices, file_numbers;
  JobSummary summary;  // frames_to_render and skipped
};
FramePlan plan_frames(const RenderJob& job, const std::vector<int>& resolved, int first_frame,
                      const JobRun& run);
// Renders the plan's frames of `source` to the job's files (the renderer made on first use).
JobSummary render_plan(const RenderJob& job, const FramePlan& plan, const FrameSource& source,
                       std::unique_ptr<Renderer>& renderer, const JobRun& run);
struct VideoFrames;  // kinema/video/video.h
// Renders `frames` into the video `video` names (its directory made, the renderer made on
// first use, run's threads and progress), as the video of one clip or of a scene.
JobSummary render_frames_to_video(const VideoFrames& frames, VideoOptions video,
                                  std::unique_ptr<Renderer>& renderer, const JobRun& run);
// One audio input per motion at most: InputError (subject "audio") for more.
void check_audio_count(const RenderJob& job, std::size_t motion_count);
// A video is one file: InputError (subject "shard") for a run split into shards.
void check_video_run(const VideoOptions& video, const JobRun& run);
// With skip_existing, when the video's file exists: the summary of a run that skipped it.
std::optional<JobSummary> video_skipped(const RenderJob& job, const VideoOptions& video,
                                        const JobRun& run);

// The checks on an output pattern, given the frame number of the first file and how many
// files it names: a %d field for more than one, a format kinema writes, alpha with
// `transparent`. InputError (subject "output") otherwise.
void check_output_pattern(const std::string& pattern, int first_frame_number, int file_count,
                          bool transparent);

}  // namespace kinema::render
