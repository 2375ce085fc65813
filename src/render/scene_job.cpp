#include "kinema/render/scene_job.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/mocap/io/read_clip.h"
#include "kinema/video/video_module.h"

namespace kinema::render {
namespace {

// The clips, each at `rate` (resampled as a video at --fps-out is).
struct SceneClips {
  std::vector<Clip> clips;
  std::vector<SceneMember> members;
};

Clip read_input(const SceneJob& job, const SceneInput& input, bool with_chain, const JobRun& run) {
  ReadOptions options = job.output.read_options();
  if (!with_chain) options.chain = {};
  Clip clip =
      input.source ? *input.source : read_clip(input.skeleton_path, input.motion_path, options);
  if (run.warn)
    for (const std::string& warning : clip.warnings) run.warn(warning);
  return clip;
}

// The figure's size: the largest side of the box around its first, middle and last poses.
double figure_size(const Clip& clip) {
  Bounds box;
  Pose pose;
  const int n = clip.motion.frame_count();
  for (int f : {0, n / 2, n - 1}) {
    forward_kinematics(clip.skeleton, clip.motion.frame(f), pose);
    for (const Eigen::Vector3d& tip : pose.tip) box.extend(tip);
  }
  return (box.max - box.min).maxCoeff();
}

// Whether the file at `path` holds joint positions, by its name or its first bytes
// (standard input cannot be looked at before it is read: no).
bool holds_positions(const std::string& path) {
  if (path == "-") return false;
  std::ifstream in(path, std::ios::binary);
  std::string start(4096, '\0');
  in.read(start.data(), std::streamsize(start.size()));
  start.resize(std::size_t(std::max<std::streamsize>(in.gcount(), 0)));
  return is_joint_positions(path, start);
}

}  // namespace

std::vector<bool> chain_takers(const std::vector<SceneInput>& inputs) {
  std::vector<bool> takes;
  for (const SceneInput& input : inputs)
    takes.push_back(!input.source && !input.skeleton_path.empty() &&
                    holds_positions(input.skeleton_path));
  if (!takes.empty() && std::find(takes.begin(), takes.end(), true) == takes.end()) takes[0] = true;
  return takes;
}

void warn_of_sizes(const std::vector<Clip>& clips, const std::vector<std::string>& names,
                   const std::function<void(const std::string&)>& warn) {
  std::size_t small = 0, large = 0;
  std::vector<double> sizes;
  for (const Clip& clip : clips) sizes.push_back(figure_size(clip));
  for (std::size_t m = 1; m < sizes.size(); ++m) {
    if (sizes[m] < sizes[small]) small = m;
    if (sizes[m] > sizes[large]) large = m;
  }
  if (!warn || !(sizes[large] > 3.0 * sizes[small])) return;
  char ratio[32];
  std::snprintf(ratio, sizeof ratio, "%.0f", sizes[large] / std::max(sizes[small], 1e-12));
  warn(names[large] + " is " + ratio + " times the size of " + names[small] +
       ": different length units? Both are drawn at their own size in one world");
}

namespace {

// Rate of the scene: the video's, else the ground truth's.
SceneClips read_scene(const SceneJob& job, const std::optional<VideoOptions>& video,
                      const JobRun& run) {
  SceneClips scene;
  scene.clips.reserve(job.motions.size());
  const std::vector<bool> takers = chain_takers(job.motions);
  for (std::size_t m = 0; m < job.motions.size(); ++m)
    scene.clips.push_back(read_input(job, job.motions[m], takers[m], run));
  const double rate =
      video ? video->frames_per_second : scene.clips.front().motion.frames_per_second;
  const std::vector<std::string> names = job.names();
  for (std::size_t m = 0; m < scene.clips.size(); ++m) {
    Clip& clip = scene.clips[m];
    if (clip.motion.frame_count() == 0)
      throw InputError(names[m] + ": the motion has no frames to render", "frames");
    if (clip.motion.frames_per_second != rate)
      clip.motion = warp_motion(clip.skeleton, clip.motion, fps_warp(clip.motion, rate));
  }
  warn_of_sizes(scene.clips, names, run.warn);
  for (std::size_t m = 0; m < scene.clips.size(); ++m)
    scene.members.push_back({&scene.clips[m].skeleton, &scene.clips[m].motion, names[m], {}});
  return scene;
}

}  // namespace

std::vector<std::string> input_names(const std::vector<SceneInput>& inputs) {
  std::vector<std::string> out;
  for (std::size_t m = 0; m < inputs.size(); ++m) {
    const SceneInput& input = inputs[m];
    if (!input.name.empty()) {
      out.push_back(input.name);
      continue;
    }
    const std::string& path = input.motion_path.empty() ? input.skeleton_path : input.motion_path;
    const std::string stem = std::filesystem::path(path).stem().string();
    out.push_back(stem.empty() || path == "-" ? "motion " + std::to_string(m + 1) : stem);
  }
  return out;
}

std::vector<std::string> SceneJob::names() const { return input_names(motions); }

void SceneJob::validate() const {
  if (motions.empty()) throw InputError("no motion to render", "motions");
  output.validate();
  if (output.warp.requested())
    throw InputError("a warp is of one motion; warp each file first (kinema warp)", "warp");
  check_scene_options(scene);
  check_audio_count(output, motions.size());
  if (output.video() && !output.frames.list.every_frame())
    throw InputError(
        "a list of frames does not go with the video of several motions (it has every frame)",
        "frames");
}

JobSummary SceneJob::run(std::unique_ptr<Renderer>& renderer, const JobRun& run) const {
  validate();
  const std::optional<VideoOptions> video = output.video();
  if (video) {
    check_video_run(*video, run);
    if (const std::optional<JobSummary> skipped = video_skipped(output, *video, run))
      return *skipped;
  }
  const SceneClips clips = read_scene(*this, video, run);
  // The view (all of each motion) is the same for every shard.
  const std::unique_ptr<SceneView> view = SceneView::analyse(clips.members, output.clip, scene);
  if (video)
    return render_frames_to_video({*view, view->frame_count(), view->options()}, *video, renderer,
                                  run);
  // Frames are numbered from 0 at the scene's rate; the plan checks before anything is
  // written.
  const std::vector<int> resolved =
      resolve_frame_list(output.frames.list, 0, view->frame_count() - 1);
  const FramePlan plan = plan_frames(output, resolved, 0, run);
  return render_plan(output, plan, *view, renderer, run);
}

}  // namespace kinema::render
