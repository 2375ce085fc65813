// The scene job: several motions rendered together (scene_view.h) to one image per frame or
// one video, as RenderJob renders one. What the two share has one owner: RenderJob's output,
// size, camera, style, frames, video and reading options (its paths and warp unused), and
// its frame plan and video checks (render_job.h). `kinema render` with several motions runs
// one.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "kinema/render/render_job.h"
#include "kinema/render/scene_view.h"

namespace kinema::render {

// One motion of the scene, as read_clip takes its paths, or held in memory.
struct SceneInput {
  std::string skeleton_path, motion_path;
  std::shared_ptr<const Clip> source;
  std::string name;  // empty: the motion file's stem (the skeleton's for a BVH file)
};

// The names of `inputs` as captions show them: each input's, or its file's stem (the motion's,
// else the skeleton's: a BVH file), or "motion N" for one held in memory or read from standard
// input.
std::vector<std::string> input_names(const std::vector<SceneInput>& inputs);

// Which of `inputs` a chain (ChainOptions: the joints of files of joint positions) goes to:
// those whose file holds joint positions, by its name or its first bytes, or, with none, the
// first, which refuses it as one motion's file does.
std::vector<bool> chain_takers(const std::vector<SceneInput>& inputs);

// Figures of very different sizes share one camera and floor: most likely their files are
// in different length units (centimetres beside metres), which the caller should know. One
// warning through `warn` (when set) naming the largest and the smallest.
void warn_of_sizes(const std::vector<Clip>& clips, const std::vector<std::string>& names,
                   const std::function<void(const std::string&)>& warn);

struct SceneJob {
  std::vector<SceneInput> motions;  // the first is the ground truth, drawn first
  RenderJob output;                 // what a one-motion render would take, but the clip
  SceneOptions scene;

  // Every check that needs no file: RenderJob's, and InputError with subject "warp" (a warp
  // is of one motion), "columns", "offset", "frames" (a list with a video), "motions".
  void validate() const;
  // The names the captions show: each input's, or its file's stem.
  std::vector<std::string> names() const;
  // Reads every motion (warnings to run.warn), resamples each to the scene's rate (the
  // video's, or the first motion's for frames) and renders the frames the output names,
  // as RenderJob::run does; frames are numbered from 0 at the scene's rate.
  JobSummary run(std::unique_ptr<Renderer>& renderer, const JobRun& run) const;
};

}  // namespace kinema::render
