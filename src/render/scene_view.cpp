#include "kinema/render/scene_view.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>

#include "kinema/base/error.h"
#include "kinema/image/image.h"

namespace kinema::render {
namespace {

// The members' skeletons as one, each member's bones after the ones before it and its roots
// moved by its shift.
Skeleton merged_skeleton(std::span<const SceneMember> members,
                         const std::vector<Eigen::Vector3d>& shifts, std::vector<int>& first_bone) {
  Skeleton out = *members[0].skeleton;
  out.bones.clear();
  out.channel_count = 0;
  first_bone.clear();
  for (std::size_t m = 0; m < members.size(); ++m) {
    const Skeleton& skeleton = *members[m].skeleton;
    const int base = int(out.bones.size());
    first_bone.push_back(base);
    for (Bone bone : skeleton.bones) {
      if (bone.parent >= 0)
        bone.parent += base;
      else
        bone.offset += shifts[m];
      bone.channel_offset += out.channel_count;
      out.bones.push_back(std::move(bone));
    }
    out.channel_count += skeleton.channel_count;
  }
  return out;
}

// Each scene frame: every member's frame at that instant, held at its ends.
Motion merged_motion(std::span<const SceneMember> members, const std::vector<int>& lead,
                     int frame_count, int channel_count) {
  Motion out;
  out.first_frame = 0;
  out.frames_per_second = members[0].motion->frames_per_second;
  out.channel_count = channel_count;
  out.channels.resize(std::size_t(frame_count) * std::size_t(channel_count));
  for (int f = 0; f < frame_count; ++f) {
    double* row = out.frame(f).data();
    for (std::size_t m = 0; m < members.size(); ++m) {
      const Motion& motion = *members[m].motion;
      const int source = std::clamp(f - lead[m], 0, motion.frame_count() - 1);
      const std::span<const double> channels = motion.frame(source);
      row = std::copy(channels.begin(), channels.end(), row);
    }
  }
  return out;
}

std::string seconds_text(double seconds) {
  char s[32];
  std::snprintf(s, sizeof s, "%.2f s", seconds);
  return s;
}

Color hex(unsigned value) {
  return {float((value >> 16) & 0xff) / 255.0f, float((value >> 8) & 0xff) / 255.0f,
          float(value & 0xff) / 255.0f};
}

}  // namespace

Rgb text_ink(const Color& background) {
  return luminance(background) > 0.4 ? Rgb{0.12f, 0.12f, 0.14f} : Rgb{0.94f, 0.94f, 0.92f};
}

const char* to_string(SceneLayout layout) {
  return layout == SceneLayout::side ? "side" : "overlay";
}

std::optional<SceneLayout> scene_layout_from_name(std::string_view name) {
  for (SceneLayout layout : {SceneLayout::overlay, SceneLayout::side})
    if (name == to_string(layout)) return layout;
  return std::nullopt;
}

FigureStyle scene_style(const FigureStyle& base, int k) {
  if (k == 0) return base;
  // Dark and light shades of one hue (ColorBrewer's diverging schemes' ends).
  static constexpr unsigned pairs[][2] = {{0x1b7837, 0x7fbc41},
                                          {0x762a83, 0xc2a5cf},
                                          {0xb2182b, 0xf4a582},
                                          {0x01665e, 0x80cdc1},
                                          {0x8c510a, 0xdfc27d}};
  const auto& pair = pairs[std::size_t(k - 1) % std::size(pairs)];
  FigureStyle style = base;
  style.left = hex(pair[0]);
  style.right = hex(pair[1]);
  style.centre = mix(mix(style.left, style.right, 0.5f), base.centre, 0.5f);
  return style;
}

void check_scene_options(const SceneOptions& options) {
  if (options.columns < 0) throw InputError("the columns must be 1 or more", "columns");
  if (options.offset != 0 && options.layout == SceneLayout::side)
    throw InputError("an offset places the figures in one world: it goes with the overlay layout",
                     "offset");
}

std::unique_ptr<SceneView> SceneView::analyse(std::span<const SceneMember> members,
                                              const ClipOptions& clip,
                                              const SceneOptions& options) {
  if (members.empty()) throw InputError("a scene needs at least one motion");
  for (const SceneMember& member : members)
    if (member.motion->frame_count() == 0)
      throw InputError(member.name + ": the motion has no frames to render", "frames");
  check_scene_options(options);
  std::unique_ptr<SceneView> view(new SceneView);
  std::vector<Eigen::Vector3d> shifts(members.size(), Eigen::Vector3d::Zero());
  view->build(members, clip, options, shifts);
  if (options.offset == 0) return view;
  // The camera's right axis comes from a first look at the motions in place; the second
  // keeps that look (its azimuth) while the figures stand apart along it.
  const Camera camera = view->view_->camera(0);
  const Eigen::Vector3d forward = (camera.target - camera.eye).normalized();
  const Eigen::Vector3d& up = view->view_->up();
  Eigen::Vector3d right = forward.cross(camera.screen_up.value_or(up));
  right = (right - up * up.dot(right)).normalized();
  ClipOptions turned = clip;
  if (!turned.camera.azimuth_deg)
    turned.camera.azimuth_deg = azimuth_deg_of(camera.eye - camera.target, up);
  for (std::size_t m = 0; m < members.size(); ++m) shifts[m] = double(m) * options.offset * right;
  std::unique_ptr<SceneView> shifted(new SceneView);
  shifted->build(members, turned, options, shifts);
  shifted->clip_.camera = clip.camera;
  return shifted;
}

SceneView::~SceneView() = default;

void SceneView::build(std::span<const SceneMember> members, const ClipOptions& clip,
                      const SceneOptions& options, const std::vector<Eigen::Vector3d>& shifts) {
  members_.assign(members.begin(), members.end());
  options_ = options;
  clip_ = clip;
  const int count = int(members.size());
  int longest = 0;
  for (const SceneMember& member : members)
    longest = std::max(longest, member.motion->frame_count());
  for (int m = 0; m < count; ++m) {
    lead_.push_back(options.align_end ? longest - members[std::size_t(m)].motion->frame_count()
                                      : 0);
    const SceneMember& member = members[std::size_t(m)];
    styles_.push_back(member.style ? *member.style : scene_style(clip.figure, m));
  }
  const bool side = options.layout == SceneLayout::side;
  const int columns =
      side ? std::clamp(options.columns > 0 ? options.columns : count, 1, count) : 1;
  const int rows = side ? (count + columns - 1) / columns : 1;
  const int width = (clip.width - panel_gap * (columns - 1)) / columns;
  const int height = (clip.height - panel_gap * (rows - 1)) / rows;
  if (width < min_panel_width || height < min_panel_height)
    throw InputError(std::to_string(count) + " panels in " + std::to_string(columns) +
                         " columns leave each " + std::to_string(width) + "x" +
                         std::to_string(height) + " pixels of " + std::to_string(clip.width) + "x" +
                         std::to_string(clip.height) + ", under " +
                         std::to_string(min_panel_width) + "x" + std::to_string(min_panel_height) +
                         ": give a larger --size or another --columns",
                     "size");
  for (int p = 0; p < (side ? count : 1); ++p)
    panels_.push_back({(p % columns) * (width + panel_gap), (p / columns) * (height + panel_gap),
                       side ? width : clip.width, side ? height : clip.height});

  skeleton_ = merged_skeleton(members, shifts, first_bone_);
  motion_ = merged_motion(members, lead_, longest, skeleton_.channel_count);
  ClipOptions panel = clip;
  // Each motion's trails, of the joints its own skeleton names.
  std::vector<TrailJoint> trail;
  for (int m = 0; m < count; ++m) {
    const SceneMember& member = members[std::size_t(m)];
    try {
      for (TrailJoint joint : trail_joints(*member.skeleton, clip.trail)) {
        joint.bone += first_bone_[std::size_t(m)];
        trail.push_back(joint);
      }
    } catch (const InputError& e) {
      throw InputError((member.name.empty() ? "" : member.name + ": ") + e.what(), e.subject());
    }
  }
  panel.trail.clear();
  // The first motion's up: figures spread far apart (an offset, a filmstrip) would read as
  // a figure lying along the spread.
  if (!panel.up) panel.up = detect_up_axis(*members[0].skeleton, *members[0].motion);
  panel.width = panels_[0].width;
  panel.height = panels_[0].height;
  panel.label = false;  // the scene's own captions (finish)
  view_.emplace(ClipView::analyse(skeleton_, motion_, panel, std::move(trail)));
}

int SceneView::frame_count() const { return motion_.frame_count(); }
double SceneView::frames_per_second() const { return motion_.frames_per_second; }

int SceneView::member_frame(int member, int frame) const {
  const int n = members_[std::size_t(member)].motion->frame_count();
  return std::clamp(frame - lead_[std::size_t(member)], 0, n - 1);
}

bool SceneView::playing(int member, int frame) const {
  const int local = frame - lead_[std::size_t(member)];
  return local >= 0 && local < members_[std::size_t(member)].motion->frame_count();
}

Scene SceneView::scene(int frame, int panel) const {
  Scene scene = view_->stage(frame);
  const Pose pose = view_->pose(frame);
  const bool side = options_.layout == SceneLayout::side;
  for (int m = side ? panel : 0; m < (side ? panel + 1 : member_count()); ++m) {
    FigureStyle style = styles_[std::size_t(m)];
    if (!playing(m, frame)) style.opacity = options_.dimmed_opacity;
    const int bones = int(members_[std::size_t(m)].skeleton->bones.size());
    scene.figures.push_back(view_->figure(pose, style, first_bone_[std::size_t(m)], bones));
    const int trails = int(clip_.trail.size());
    if (trails > 0) scene.figures.push_back(view_->trails(frame, style, m * trails, trails));
  }
  return scene;
}

std::string SceneView::time_label(int frame) const {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f s", frame / frames_per_second());
  return text;
}

std::string SceneView::caption(int member, int frame) const {
  const std::string& name = members_[std::size_t(member)].name;
  if (playing(member, frame)) return name;
  const int lead = lead_[std::size_t(member)];
  if (frame < lead) return name + "  starts at " + seconds_text(lead / frames_per_second());
  const int last = lead + members_[std::size_t(member)].motion->frame_count() - 1;
  return name + "  ended at " + seconds_text(last / frames_per_second());
}

void SceneView::render(Renderer& renderer, int frame, Pixels& out) const {
  if (options_.layout == SceneLayout::overlay) return renderer.render(scene(frame, 0), out);
  out.width = clip_.width;
  out.height = clip_.height;
  const std::uint8_t fill[4] = {to_level(clip_.background.r), to_level(clip_.background.g),
                                to_level(clip_.background.b),
                                std::uint8_t(clip_.transparent ? 0 : 255)};
  out.rgba.resize(std::size_t(out.width) * std::size_t(out.height) * 4);
  for (std::size_t i = 0; i < out.rgba.size(); ++i) out.rgba[i] = fill[i % 4];
  for (int p = 0; p < panel_count(); ++p) {
    renderer.render(scene(frame, p), panel_pixels_);
    const PanelBox& box = panels_[std::size_t(p)];
    const std::size_t row = std::size_t(box.width) * 4;
    for (int y = 0; y < box.height; ++y)
      std::copy_n(
          panel_pixels_.rgba.begin() + std::ptrdiff_t(std::size_t(y) * row), row,
          out.rgba.begin() +
              std::ptrdiff_t((std::size_t(box.y + y) * out.width + std::size_t(box.x)) * 4));
    out.background = panel_pixels_.background;
  }
}

void SceneView::finish(int frame, const Pixels& pixels, Image& out) const {
  to_image(pixels, clip_.transparent ? 4 : 3, out);
  if (!clip_.label) return;
  const Rgb ink = text_ink(clip_.background);
  if (options_.layout == SceneLayout::side) {
    for (int p = 0; p < panel_count(); ++p) {
      const PanelBox& box = panels_[std::size_t(p)];
      const LabelLayout layout = label_layout(box.width, box.height, "");
      const int size = layout.size_px, margin = layout.margin_px;
      draw_text(out, box.x + margin, box.y + margin + size,
                fit_text_middle(caption(p, frame), size, box.width - 2 * margin), size, ink);
      draw_text(out, box.x + margin, box.y + box.height - margin, time_label(frame), size, ink);
    }
    return;
  }
  draw_label(out, time_label(frame), luminance(clip_.background));
  // A legend: each motion's two colours, then its caption.
  const LabelLayout layout = label_layout(out.width, out.height, "");
  const int size = layout.size_px, margin = layout.margin_px;
  for (int m = 0; m < member_count(); ++m) {
    const int baseline = margin + (m + 1) * (size * 4 / 3);
    const int swatch = size * 3 / 4;
    const FigureStyle& style = styles_[std::size_t(m)];
    fill(out, {style.left.r, style.left.g, style.left.b},
         {margin, baseline - swatch, margin + swatch, baseline});
    fill(out, {style.right.r, style.right.g, style.right.b},
         {margin + swatch, baseline - swatch, margin + 2 * swatch, baseline});
    const int x = margin + 2 * swatch + size / 2;
    draw_text(out, x, baseline, fit_text_middle(caption(m, frame), size, out.width - x - margin),
              size, ink);
  }
}

Image SceneView::render_image(Renderer& renderer, int frame) const {
  Pixels pixels;
  render(renderer, frame, pixels);
  Image image;
  finish(frame, pixels, image);
  return image;
}

}  // namespace kinema::render
