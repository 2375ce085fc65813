// The whole motion in one still, for a paper's figure: poses at chosen instants drawn
// together, as a strobe (in place along the path, earlier ones lighter: onion skin) or a
// filmstrip (spread along the camera's right axis at even spacing, the travel taken out).
// Several motions: one row each, at one scale. Built on the scene of several motions
// (scene_view.h): each pose is a member of one frame, so one camera frames them all.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "kinema/base/frame_list.h"
#include "kinema/render/scene_job.h"

namespace kinema::render {

enum class StillStyle { strobe, filmstrip };
const char* to_string(StillStyle style);  // "strobe", "filmstrip"
std::optional<StillStyle> still_style_from_name(std::string_view name);

struct StillOptions {
  StillStyle style = StillStyle::strobe;
  // Which poses, one of: `poses` evenly spaced from the first frame to the last (0: from the
  // length, default_pose_count), a pose every `every_seconds`, or the frames `frames` names.
  int poses = 0;
  double every_seconds = 0.0;
  FrameList frames;
  // Width and height of the whole picture (rows share the height), background (transparent
  // for none), figure style, camera angles; label: a time tick under each pose and each
  // row's name; trail: the joints whose path is drawn from the first pose to the last
  // (trail_seconds unused). The camera is fixed and orthographic: sizes and spacing read
  // true.
  ClipOptions clip;
};

// The most poses a still shows: a figure of more is a grey smear (and --every 1e-6 would
// have made millions).
inline constexpr int max_still_poses = 100;

// The picture's width and height when none is asked for: wide for a row of poses, each
// further row adding less than the first, so that a grid of rows stays a page's width.
std::pair<int, int> default_still_size(int rows);

// The number of poses a motion of `seconds` gets by default: one per 0.4 s and its ends,
// 3 to 8.
int default_pose_count(double seconds);

// The frame indices of `motion` shown: InputError (subject "frames") for a list outside it,
// "poses" for a motion of one frame (a still of it is `kinema render --frames`), and for
// more than max_still_poses.
std::vector<int> still_frames(const Motion& motion, const StillOptions& options);

struct StillJob {
  std::vector<SceneInput> motions;  // a row each, top to bottom
  std::string output_path;          // .png (or any format kinema writes)
  StillOptions still;
  MotionReadOptions reading;
  ChainOptions chain;

  // InputError with subject "poses", "every", "size", "output" for what needs no file.
  void validate() const;
  // Reads the motions, renders the still and writes it atomically.
  void run(std::unique_ptr<Renderer>& renderer, GlBackend gl,
           const std::function<void(const std::string&)>& warn = {}) const;
};

// The still of clips already read, one row each, named by `names` (with the label).
Image render_still(Renderer& renderer, const std::vector<const Clip*>& clips,
                   const std::vector<std::string>& names, const StillOptions& options);

}  // namespace kinema::render
