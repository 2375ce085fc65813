// The strip job: a before/after picture of a time warp, or of a motion against others
// (ground truth against predictions), as one image (.png or any format kinema writes) or as
// a video of the comparison (.mp4, .mkv, .webm, .gif). `kinema strip` and the Python module
// fill one in, call validate() and run().
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kinema/align/align.h"
#include "kinema/mocap/clip.h"
#include "kinema/mocap/motion.h"
#include "kinema/mocap/positions/read_positions.h"
#include "kinema/mocap/timewarp.h"
#include "kinema/render/gl_backend.h"
#include "kinema/render/renderer.h"
#include "kinema/render/scene_job.h"
#include "kinema/render/strip.h"
#include "kinema/render/video.h"

namespace kinema::render {

// How a strip job runs; the caller reports progress and warnings.
struct StripRun {
  GlBackend gl = GlBackend::automatic;  // for the renderer made on first use
  // Warnings of lenient reading ("path:line: ..."), one call each.
  std::function<void(const std::string&)> warn;
  // Called as each of `total` pictures is made: every video frame, or the one image before it
  // is written, so that a caller can stop the run (by throwing) with nothing written.
  std::function<void(int done, int total)> progress;
};

struct StripJob {
  std::string skeleton_path, motion_path;  // as read_clip takes them: the original
  // The original itself, when the caller holds it in memory (the Python module), instead
  // of the two paths; `source_name` then names it in the title.
  std::shared_ptr<const Clip> source;
  std::string source_name = "clip";
  // Either a warp of the original, or other motions to compare with, a row each under the
  // first (the first the ground truth, the others predictions). Each as read_clip takes its
  // paths, with a skeleton of its own (an AMC with its ASF, a BVH, joint positions); or a
  // motion path alone, for the original's skeleton (read_other_motion: an AMC of its ASF, a
  // BVH of its joints, joint positions of its chain); or held in memory (`source`).
  WarpRequest warp;
  std::vector<SceneInput> after;
  // The other motions' rates: none, what each file records (a clip in memory: its own); one,
  // every other motion's; else one each.
  std::vector<double> fps_after;
  // The rows' names, the first's first; empty: each input's name, else its file's stem
  // (input_names, scene_job.h), and for a warp "original" and "warped".
  std::vector<std::string> names;
  // With other motions: align each to the original first (align.h), and show it aligned.
  // With one, the plot shows the alignment; with more, there is no plot (each has a curve
  // of its own: strip them one at a time to see it).
  bool align = false;
  AlignOptions align_options;
  // How the warp is named in the title ("--map 130:190"); empty: in the library's words.
  std::string warp_label;
  MotionReadOptions reading;  // lenient reading
  // For joint positions (read_positions.h): the files of joint positions take it; when none
  // of them is, the original does (and says it is not).
  ChainOptions chain;
  std::string output_path;
  StripOptions strip;  // the title is filled in by run()
  // Video output only: its frame rate (default_frames_per_second of the format).
  std::optional<double> fps_out;

  // Every check that needs no file: InputError with the subject of what is wrong ("warp",
  // "align", "after", "fps_after", "names", "fps_out", "output", "columns", "cell").
  void validate() const;
  // The rows' names: `names`, or as said there.
  std::vector<std::string> row_names() const;
  // The video the output names, checked (the size is checked when the strip is laid out);
  // none for an image.
  std::optional<VideoOptions> video() const;
  // Reads the motions, lays out the strip and writes it (atomically). InputError on bad
  // input or a failed write.
  void run(const StripRun& run = {}) const;
  // The same with a renderer the caller keeps (one OpenGL context for many jobs), made
  // with run.gl on first use, once the motions are read, as RenderJob::run does.
  void run(std::unique_ptr<Renderer>& renderer, const StripRun& run) const;
};

}  // namespace kinema::render
