// Several motions in one picture: ground truth beside predictions. The motions are merged
// into one clip (their skeletons side by side, each frame the motions' frames at one instant),
// so that ClipView works out one camera path and one floor for all of them, as it does for
// one motion; each motion is then drawn from its own bones in its own colours.
//
// Time: every motion is at the scene's rate (the caller resamples them, scene_job.h), and
// frame f of the scene is the instant f / rate of each. A motion that has ended holds its
// last pose, dimmed (and one that starts late, with align_end, its first).
//
// Layouts: overlay draws every figure in one world seen by one camera that frames them all
// (with `offset`, each next figure shifted along the camera's right axis, as fairmotion's
// side-by-side); side draws each motion in its own panel, a row or a grid, every panel seen
// by the same camera at each frame, so that their speeds and places compare.
//
// Trails (ClipOptions::trail): each motion's, of the joints its own skeleton names, in its
// colours (ClipView::trails of the merged clip).
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/render/clip_view.h"
#include "kinema/render/sequence.h"

namespace kinema::render {

enum class SceneLayout { overlay, side };
const char* to_string(SceneLayout layout);  // "overlay", "side"
std::optional<SceneLayout> scene_layout_from_name(std::string_view name);

// One motion of a scene, at the scene's rate. The skeleton and motion must outlive the view.
struct SceneMember {
  const Skeleton* skeleton = nullptr;
  const Motion* motion = nullptr;
  std::string name;                  // its caption with --label
  std::optional<FigureStyle> style;  // none: scene_style() of its place
};

struct SceneOptions {
  SceneLayout layout = SceneLayout::overlay;
  int columns = 0;         // side: panels per row; 0: one row
  double offset = 0.0;     // overlay: length units between one figure and the next
  bool align_end = false;  // the motions end together, rather than start together
  // How opaque a motion is before it starts or after it ends.
  float dimmed_opacity = 0.35f;
};

// The checks on `options` that need no motion: InputError (subject "offset") for an offset
// with the side layout, "columns" for columns below 0.
void check_scene_options(const SceneOptions& options);

// The smallest panel of the side layout: below it a figure and its caption do not read.
inline constexpr int min_panel_width = 64;
inline constexpr int min_panel_height = 48;
// The pixels between two panels.
inline constexpr int panel_gap = 2;

// The colours of a scene's k-th motion (from 0): the first keeps `base` (the ground truth
// looks as it does alone); the next ones a dark and a light shade of one hue each for the
// left and the right side (green, purple, red, teal, brown, then again), hues apart from the
// first's blue and orange and from each other, which also differ in lightness.
FigureStyle scene_style(const FigureStyle& base, int k);

// Dark text on a light background, light text on a dark one: captions and ticks.
Rgb text_ink(const Color& background);

struct PanelBox {
  int x = 0, y = 0, width = 0, height = 0;
};

class SceneView : public FrameSource {
 public:
  // The members' motions must all be at one rate. `clip` gives the picture's size, camera,
  // style, background and label. InputError (subject "columns" or "size") when the panels
  // do not fit the size, "offset" for an offset with the side layout.
  static std::unique_ptr<SceneView> analyse(std::span<const SceneMember> members,
                                            const ClipOptions& clip, const SceneOptions& options);
  ~SceneView() override;
  SceneView(const SceneView&) = delete;
  SceneView& operator=(const SceneView&) = delete;

  int frame_count() const;
  double frames_per_second() const;
  int member_count() const { return int(members_.size()); }
  int panel_count() const { return int(panels_.size()); }
  const PanelBox& panel(int p) const { return panels_[std::size_t(p)]; }
  const ClipOptions& options() const { return clip_; }
  // The frame of member m's motion shown at scene frame f, and whether the motion is playing
  // there (not before its start or past its end).
  int member_frame(int member, int frame) const;
  bool playing(int member, int frame) const;
  // The 3-D picture of panel `p` at frame f (overlay: the only panel, every figure).
  Scene scene(int frame, int panel) const;
  // "1.250 s": the scene's time at frame f.
  std::string time_label(int frame) const;
  // What member m's caption says at frame f: its name, and "ended at 3.29 s" when it has.
  std::string caption(int member, int frame) const;

  int frame_number(int frame) const override { return frame; }
  void render(Renderer& renderer, int frame, Pixels& out) const override;
  void finish(int frame, const Pixels& pixels, Image& out) const override;
  Image render_image(Renderer& renderer, int frame) const;

 private:
  SceneView() = default;
  void build(std::span<const SceneMember> members, const ClipOptions& clip,
             const SceneOptions& options, const std::vector<Eigen::Vector3d>& shifts);

  std::vector<SceneMember> members_;
  SceneOptions options_;
  ClipOptions clip_;                 // the whole picture's
  std::vector<int> first_bone_;      // of each member in the merged skeleton
  std::vector<int> lead_;            // scene frames before each member starts
  std::vector<FigureStyle> styles_;  // each member's
  std::vector<PanelBox> panels_;
  Skeleton skeleton_;             // the members' skeletons merged
  Motion motion_;                 // their frames merged, at each instant
  std::optional<ClipView> view_;  // of the merged clip, at a panel's size
  mutable Pixels panel_pixels_;   // render() only: one panel before it is placed
};

}  // namespace kinema::render
