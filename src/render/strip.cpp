#include "kinema/render/strip.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <numbers>
#include <utility>

#include "kinema/base/error.h"
#include "kinema/base/number_format.h"
#include "kinema/base/text.h"
#include "kinema/image/image.h"
#include "nice_step.h"

namespace kinema::render {
namespace {

constexpr int gap_px = 4;  // between cells, rows and the plot

// The azimuth that puts the camera at the right side of the original's travel, so that the
// figure moves left to right: the default three-quarter view (camera.h: the figure's left
// side turned 30° towards where it goes) turned 150° on, so that the same rule decides
// whether the figure travels at all.
std::optional<double> side_azimuth_deg(const Skeleton& skeleton, const Motion& motion,
                                       const ClipOptions& clip) {
  const int n = motion.frame_count();
  if (n < 2) return std::nullopt;
  const Eigen::Vector3d up = Eigen::Vector3d::Unit(int(up_axis(skeleton, motion, clip)));
  const double height = figure_height(skeleton, motion, up);
  Pose first, last;
  forward_kinematics(skeleton, motion.frame(0), first);
  forward_kinematics(skeleton, motion.frame(n - 1), last);
  return default_azimuth_deg(first.tip[0], last.tip[0], up, height) - 150.0;
}

void text(Image& image, int x, int y, const std::string& s, int size, const Color& color,
          AlignX align_x = AlignX::left, AlignY align_y = AlignY::baseline) {
  draw_text(image, x, y, s, size, to_rgb(color), align_x, align_y);
}

std::string seconds_text(double seconds) {
  char s[32];
  std::snprintf(s, sizeof s, "%.2f s", seconds);
  return s;
}

// The time first: it is what a narrow cell keeps (draw_label drops fields from the end).
std::string cell_label(const Motion& motion, double seconds) {
  return seconds_text(seconds) + "  frame " +
         std::to_string(motion.frame_number(frame_index_at(motion, seconds)));
}

std::string ended_text(const Motion& motion) {
  return "ended at " + seconds_text(motion.duration_seconds());
}

// A small circle (for markers) as a closed polyline.
Polyline2D circle(float x, float y, float radius, const Color& color, float width) {
  Polyline2D line{{}, color, width};
  for (int i = 0; i <= 16; ++i) {
    const float a = float(i) * 2.0f * std::numbers::pi_v<float> / 16.0f;
    line.points.emplace_back(x + radius * std::cos(a), y + radius * std::sin(a));
  }
  return line;
}

// The plot's axes: frame numbers when both motions have one rate, else seconds (an --fps
// warp changes the rate: in frames its identity would be a slope of the rate ratio).
struct PlotAxes {
  bool seconds = false;
  int first = 1, old_first = 1;  // old_first differs for an alignment's other motion
  double old_rate = 1, new_rate = 1;
  double old_value(double old_index) const {
    return seconds ? old_index / old_rate : old_first + old_index;
  }
  double new_value(double new_index) const {
    return seconds ? new_index / new_rate : first + new_index;
  }
  double old_index(double old_value) const {
    return seconds ? old_value * old_rate : old_value - old_first;
  }
  double new_index(double new_value) const {
    return seconds ? new_value * new_rate : new_value - first;
  }
};

// The axes of a plot of `curve` from `before` to `after`, or of an alignment's.
PlotAxes plot_axes(const Motion& before, const Motion& after, const StripAlignment* alignment) {
  if (!alignment)
    return {before.frames_per_second != after.frames_per_second, before.first_frame,
            before.first_frame, before.frames_per_second, after.frames_per_second};
  return {before.frames_per_second != alignment->motion_frames_per_second, before.first_frame,
          alignment->motion_first_frame, alignment->motion_frames_per_second,
          after.frames_per_second};
}

// Light where two frames are alike, dark where they differ: the DTW path runs along the
// light valley. Square roots of the distances (distances in heights, not their squares),
// up to the 95th percentile, so that a few far-apart poses do not wash the rest out.
std::array<float, 3> heat_color(float value) {
  static constexpr std::array<std::array<float, 3>, 3> stops{
      {{0.99f, 0.96f, 0.82f}, {0.47f, 0.67f, 0.80f}, {0.13f, 0.17f, 0.38f}}};
  const float t = std::clamp(value, 0.0f, 1.0f) * 2.0f;
  const int k = std::min(int(t), 1);
  const float u = t - float(k);
  std::array<float, 3> rgb{};
  for (int c = 0; c < 3; ++c)
    rgb[std::size_t(c)] = stops[std::size_t(k)][std::size_t(c)] * (1 - u) +
                          stops[std::size_t(k) + 1][std::size_t(c)] * u;
  return rgb;
}

// The heat map of the alignment's distances in the plotting area (left, top, width,
// height) of `image`, reading each pixel's frames through the axes.
void paint_heat_map(Image& image, const StripAlignment& alignment, const PlotAxes& axes, int left,
                    int top, int width, int height, double lo, double hi) {
  const DistanceMap& map = alignment.map;
  if (map.values.empty()) return;
  std::vector<float> roots(map.values.size());
  for (std::size_t k = 0; k < roots.size(); ++k) roots[k] = std::sqrt(map.values[k]);
  std::vector<float> sorted = roots;
  const std::size_t at = sorted.size() * 95 / 100;
  std::nth_element(sorted.begin(), sorted.begin() + long(at), sorted.end());
  const float scale = sorted[at] > 0 ? 1.0f / sorted[at] : 1.0f;
  const double common = alignment.common_frames_per_second;
  for (int y = top; y < top + height; ++y) {
    const double new_value = lo + double(top + height - y) / height * (hi - lo);
    const double row = axes.new_index(new_value) * common / axes.new_rate / map.step_rows;
    const long r = std::lround(row);
    if (r < 0 || r >= map.rows) continue;
    for (int x = left; x < left + width; ++x) {
      const double old_value = lo + double(x - left) / width * (hi - lo);
      const long c =
          std::lround(axes.old_index(old_value) * common / axes.old_rate / map.step_cols);
      if (c < 0 || c >= map.cols) continue;
      const std::array<float, 3> rgb =
          heat_color(roots[std::size_t(r) * std::size_t(map.cols) + std::size_t(c)] * scale);
      std::uint8_t* p = image.pixel(x, y);
      for (int k = 0; k < 3; ++k) p[k] = to_level(rgb[std::size_t(k)]);
    }
  }
}

// `over` (RGBA, straight alpha) laid over `under` (RGB) of the same size.
void composite(Image& under, const Image& over) {
  for (int y = 0; y < under.height; ++y)
    for (int x = 0; x < under.width; ++x) {
      std::uint8_t* u = under.pixel(x, y);
      const std::uint8_t* o = over.pixel(x, y);
      const int a = o[3];
      for (int k = 0; k < 3; ++k) u[k] = std::uint8_t((o[k] * a + u[k] * (255 - a) + 127) / 255);
    }
}

struct PlotFrame {
  int left, top, width, height;  // the plotting area inside the plot image, in pixels
  double lo, hi;                 // the range of both axes
  Eigen::Vector2f at(double old_value, double new_value) const {
    return {float(left + (old_value - lo) / (hi - lo) * width),
            float(top + height - (new_value - lo) / (hi - lo) * height)};
  }
};

// The legend goes right of the plotting area on a wide plot, beneath it in two columns on a
// narrower one, and in one column on a plot too narrow for two (a strip of one 80 px cell).
int legend_columns_below(int width, int font) {
  return width >= font * 40 ? 0 : width >= font * 20 ? 2 : 1;
}
// The plot's margins around its plotting area, in text heights, by legend_columns_below: a
// narrow plot keeps less room on the left for the ticks' numbers (small text), and beneath
// it the legend's rows.
struct PlotMargins {
  int left, right, legend_rows;
};
PlotMargins plot_margins(int width, int font) {
  static constexpr PlotMargins by_columns_below[] = {{5, 14, 0}, {3, 1, 4}, {5, 2, 2}};
  return by_columns_below[legend_columns_below(width, font)];
}
// The room beneath the plotting area for the legend's rows.
int legend_room_below(int width, int font) {
  const int rows = plot_margins(width, font).legend_rows;
  return rows ? font * 3 + rows * font * 3 / 2 : 0;
}
int plot_height_for(int rows_height, int width, int font) {
  return std::max(font * 12, rows_height) + legend_room_below(width, font);
}

// What the parts of a warp curve plot share: its inks, text sizes, axes, plotting area and
// ticks' spacing.
struct Plot {
  Color background, ink, faint, mid, path;
  Color curve{0.80f, 0.16f, 0.30f};
  Color pin{0.10f, 0.10f, 0.10f};
  int width = 0, height = 0, font = 0, small = 0;
  const StripAlignment* alignment = nullptr;
  PlotAxes axes;
  PlotFrame f{};
  double x_step = 1, y_step = 1;

  template <class Each>
  void ticks(double step, const Each& each) const {
    for (double v = std::ceil(f.lo / step) * step; v <= f.hi + 1e-9; v += step) each(v);
  }
  Eigen::Vector2f knot_at(const WarpKnot& k) const {
    return f.at(axes.old_value(k.old_frame), axes.new_value(k.new_frame));
  }
};

Plot make_plot(const Motion& before, const Motion& after, int width, int height, int font,
               const Color& background, const Color& ink, const StripAlignment* alignment) {
  Plot p;
  p.background = background, p.ink = ink;
  p.faint = mix(background, ink, 0.18f), p.mid = mix(background, ink, 0.45f);
  p.path = mix(ink, p.curve, 0.35f);
  p.width = width, p.height = height, p.font = font, p.small = std::max(10, font * 4 / 5);
  p.alignment = alignment;
  p.axes = plot_axes(before, after, alignment);
  const double lo = std::min(p.axes.old_value(0), p.axes.new_value(0));
  const int old_frames = alignment ? alignment->motion_frames : before.frame_count();
  const double hi =
      std::max({p.axes.old_value(old_frames - 1), p.axes.new_value(after.frame_count() - 1),
                lo + (p.axes.seconds ? 0.1 : 1.0)});
  const PlotMargins margins = plot_margins(width, font);
  p.f = {font * margins.left,
         font * 2,
         width - font * (margins.left + margins.right),
         height - font * 5 - legend_room_below(width, font),
         lo,
         hi};
  // About one tick per five text heights along each axis (nice_step(2 L) lies in
  // (0.8 L, 2 L]), and at least two ticks on an axis with room for two numbers.
  const auto tick_step = [&](int pixels) {
    const double range = p.f.hi - p.f.lo;
    const int room = pixels / (font * 5);  // numbers that fit
    return nice_step(room >= 2 ? std::min(2.0 * range / room, range / 2.0) : range);
  };
  p.x_step = tick_step(p.f.width), p.y_step = tick_step(p.f.height);
  return p;
}

// The grid, the axes, the identity (dashed: where a frame would land without the warp) and,
// for an alignment, the DTW's staircase, thin, under the curve made of it.
void add_plot_grid(const Plot& p, Scene& scene) {
  const PlotFrame& f = p.f;
  p.ticks(p.x_step, [&](double v) {
    scene.lines.push_back({{f.at(v, f.lo), f.at(v, f.hi)}, p.faint, 1.0f});
  });
  p.ticks(p.y_step, [&](double v) {
    scene.lines.push_back({{f.at(f.lo, v), f.at(f.hi, v)}, p.faint, 1.0f});
  });
  scene.lines.push_back({{f.at(f.lo, f.hi), f.at(f.lo, f.lo), f.at(f.hi, f.lo)}, p.mid, 1.5f});
  const Eigen::Vector2f a = f.at(f.lo, f.lo), b = f.at(f.hi, f.hi);
  const float length = (b - a).norm(), dash = 8.0f;
  for (float s = 0; s < length; s += 2 * dash)
    scene.lines.push_back(
        {{a + (b - a) * (s / length), a + (b - a) * (std::min(s + dash, length) / length)},
         p.mid,
         1.5f});
  if (!p.alignment) return;
  Polyline2D path{{}, p.path, 1.0f};
  const double common = p.alignment->common_frames_per_second;
  for (const auto& [i, j] : p.alignment->path)
    path.points.push_back(f.at(p.axes.old_value(j * p.axes.old_rate / common),
                               p.axes.new_value(i * p.axes.new_rate / common)));
  scene.lines.push_back(path);
}

// The curve, where the columns sample it (the pose the bottom row shows at each instant),
// its pins as diamonds, and the cursor at `cursor` seconds.
void add_plot_curve(const Plot& p, const Motion& after, const WarpCurve& curve,
                    const std::vector<double>& instants, std::optional<double> cursor,
                    Scene& scene) {
  Polyline2D warp{{}, p.curve, 2.5f};
  for (const WarpKnot& k : curve.knots()) warp.points.push_back(p.knot_at(k));
  scene.lines.push_back(warp);
  const auto on_curve = [&](double n) {
    return p.f.at(p.axes.old_value(curve.old_frame_at(n)), p.axes.new_value(n));
  };
  for (double t : instants) {
    if (ended_at(after, t)) continue;
    const Eigen::Vector2f at = on_curve(frame_index_at(after, t));
    scene.lines.push_back(circle(at.x(), at.y(), 3.0f, p.curve, 2.0f));
  }
  for (const WarpKnot& k : curve.knots()) {
    if (!k.pinned) continue;
    const Eigen::Vector2f at = p.knot_at(k);
    const float r = 6.0f;
    scene.lines.push_back({{{at.x() - r, at.y()},
                            {at.x(), at.y() - r},
                            {at.x() + r, at.y()},
                            {at.x(), at.y() + r},
                            {at.x() - r, at.y()}},
                           p.pin,
                           2.0f});
  }
  if (!cursor) return;
  const Eigen::Vector2f at =
      on_curve(std::min(*cursor * after.frames_per_second, double(after.frame_count() - 1)));
  scene.lines.push_back(
      {{{at.x(), float(p.f.top)}, {at.x(), float(p.f.top + p.f.height)}}, p.ink, 1.5f});
  scene.lines.push_back(circle(at.x(), at.y(), 5.0f, p.ink, 2.5f));
}

// The ticks' numbers, the axes' titles and each pin as it is written on the command line.
void draw_plot_text(const Plot& p, const WarpCurve& curve, Image& plot) {
  const PlotFrame& f = p.f;
  const int font = p.font, small = p.small;
  const auto tick_text = [](double v) {
    char s[32];
    std::snprintf(s, sizeof s, "%g", std::abs(v) < 1e-9 ? 0.0 : v);
    return std::string(s);
  };
  p.ticks(p.x_step, [&](double v) {
    const Eigen::Vector2f x = f.at(v, f.lo);
    text(plot, int(x.x()), int(x.y()) + small + 4, tick_text(v), small, p.mid, AlignX::center);
  });
  p.ticks(p.y_step, [&](double v) {
    const Eigen::Vector2f y = f.at(f.lo, v);
    text(plot, int(y.x()) - 6, int(y.y()) + small / 3, tick_text(v), small, p.mid, AlignX::right);
  });
  const bool seconds = p.axes.seconds;
  const std::string x_title = p.alignment ? (seconds ? "motion (s)" : "motion frame")
                                          : (seconds ? "original (s)" : "old frame (original)");
  const std::string y_title = p.alignment ? (seconds ? "reference (s)" : "reference frame")
                                          : (seconds ? "warped (s)" : "new frame (warped)");
  text(plot, f.left + f.width / 2, f.top + f.height + font * 3 - font / 3,
       fit_text_middle(x_title, font, p.width), font, p.ink, AlignX::center);
  text(plot, std::max(2, f.left - font * 4), f.top - font * 2 / 3,
       fit_text_middle(y_title, font, p.width - 4), font, p.ink);
  for (const WarpKnot& k : curve.knots()) {
    if (!k.pinned) continue;
    const Eigen::Vector2f at = p.knot_at(k);
    char s[48];  // OLD:NEW
    std::snprintf(s, sizeof s, "%g:%g", p.axes.old_first + k.old_frame, p.axes.first + k.new_frame);
    text(plot, int(at.x()) + 9, int(at.y()) - 6, s, small, p.pin);
  }
}

// The legend, right of the plot, or beneath it in legend_columns_below columns.
void draw_plot_legend(const Plot& p, Image& plot) {
  const int font = p.font, columns_below = legend_columns_below(p.width, font);
  const bool right = columns_below == 0;
  int entry = 0;
  const auto legend = [&](const std::string& s, const Color& c) {
    const int column = right ? 0 : entry % columns_below;
    const int row = right ? entry : entry / columns_below;
    const int lx = right ? p.f.left + p.f.width + font * 2 : font / 2 + column * (p.width / 2);
    const int ly = right ? p.f.top + font + row * font * 3 / 2
                         : p.f.top + p.f.height + font * 5 + row * font * 3 / 2;
    text(plot, lx + font * 2, ly, s, p.small, p.ink, AlignX::left, AlignY::baseline);
    fill(plot, {c.r, c.g, c.b},
         {lx, ly - p.small / 2 - 1, lx + font * 3 / 2, ly - p.small / 2 + 2});
    ++entry;
  };
  legend(columns_below == 1 ? "curve" : "warp curve", p.curve);
  legend(right ? "identity (dashed)" : "identity", p.mid);
  if (p.alignment)
    legend(right ? "DTW path (light: alike)" : "DTW path", p.path);
  else
    legend(right ? "pins (diamonds)" : "pins", p.pin);
  legend(right ? "columns (dots)" : "columns", p.curve);
}

// The warp curve plot, drawn by the renderer (lines) and draw_text (text). With a
// `cursor` (seconds), a vertical line and a dot mark that instant on the curve.
Image render_plot(Renderer& renderer, const Motion& before, const Motion& after,
                  const WarpCurve& curve, const std::vector<double>& instants, int width,
                  int height, int font, const Color& background, const Color& ink,
                  const StripAlignment* alignment, std::optional<double> cursor = std::nullopt) {
  const Plot p = make_plot(before, after, width, height, font, background, ink, alignment);
  Scene scene;
  scene.width = width;
  scene.height = height;
  scene.background = background;
  scene.transparent = alignment != nullptr;  // laid over the heat map
  add_plot_grid(p, scene);
  add_plot_curve(p, after, curve, instants, cursor, scene);
  const Pixels& pixels = renderer.render(scene);
  Image plot = to_image(pixels, 3);
  if (alignment) {
    const Image lines = to_image(pixels, 4);
    fill(plot, {background.r, background.g, background.b});
    const PlotFrame& f = p.f;
    paint_heat_map(plot, *alignment, p.axes, f.left, f.top, f.width, f.height, f.lo, f.hi);
    composite(plot, lines);
  }
  draw_plot_text(p, curve, plot);
  draw_plot_legend(p, plot);
  return plot;
}

// The inks of a strip on its background.
struct Inks {
  Color background, ink, page;
  explicit Inks(const Color& b)
      : background(b),
        ink(luminance(b) < 0.45 ? Color{0.93f, 0.93f, 0.93f} : Color{0.12f, 0.12f, 0.13f}),
        page(mix(b, ink, 0.08f)) {}
};

ClipOptions cell_clip_options(const Skeleton& skeleton, const Motion& before,
                              const StripOptions& options) {
  ClipOptions clip = options.clip;
  clip.width = options.cell_width;
  clip.height = options.cell_height;
  clip.camera.mode = CameraMode::fixed;
  clip.label = false;
  clip.transparent = false;
  if (!clip.camera.azimuth_deg) clip.camera.azimuth_deg = side_azimuth_deg(skeleton, before, clip);
  return clip;
}

// Whether two skeletons pose alike: the same bones, channels and rest geometry, so that a
// frame drawn on either gives the same figure (forward_kinematics reads nothing else).
bool same_bones(const Skeleton& a, const Skeleton& b) {
  if (&a == &b) return true;
  if (a.bones.size() != b.bones.size() || a.channel_count != b.channel_count) return false;
  for (std::size_t i = 0; i < a.bones.size(); ++i) {
    const Bone &x = a.bones[i], &y = b.bones[i];
    if (x.name != y.name || x.parent != y.parent || x.dofs != y.dofs || x.offset != y.offset ||
        x.direction != y.direction || x.length != y.length || x.axis != y.axis ||
        x.rotations_about_own_axes != y.rotations_about_own_axes ||
        x.forced_rotations != y.forced_rotations || x.channel_offset != y.channel_offset)
      return false;
  }
  return true;
}

// Every row's motion in one clip, so that one view lays one floor under all of them and a
// camera can frame any of their poses: the rows' frames one row after the other (row k's
// frame i is frame start[k] + i). Rows of one skeleton share it, as a motion and its warp
// do. Rows of different skeletons stand in a merged one, a group of bones each, and every
// frame poses each group at that frame's instant (held at its ends), so that the floor and
// the fixed camera take all of them in; a row is drawn from its own bones.
struct StripClip {
  Skeleton skeleton;
  Motion motion;
  std::vector<int> start, first_bone, bone_count;
  bool merged = false;
};

void shared_clip(std::span<const StripRow> rows, StripClip& out) {
  out.skeleton = *rows[0].skeleton;
  out.motion = *rows[0].motion;
  out.motion.channels.clear();
  for (const StripRow& row : rows) {
    out.start.push_back(out.motion.frame_count());
    out.first_bone.push_back(0);
    out.bone_count.push_back(int(out.skeleton.bones.size()));
    const std::vector<double>& channels = row.motion->channels;
    out.motion.channels.insert(out.motion.channels.end(), channels.begin(), channels.end());
  }
}

void merged_clip(std::span<const StripRow> rows, StripClip& out) {
  out.merged = true;
  out.skeleton = *rows[0].skeleton;
  out.skeleton.bones.clear();
  out.skeleton.channel_count = 0;
  for (const StripRow& row : rows) {
    const int base = int(out.skeleton.bones.size());
    out.first_bone.push_back(base);
    out.bone_count.push_back(int(row.skeleton->bones.size()));
    for (Bone bone : row.skeleton->bones) {
      if (bone.parent >= 0) bone.parent += base;
      bone.channel_offset += out.skeleton.channel_count;
      out.skeleton.bones.push_back(std::move(bone));
    }
    out.skeleton.channel_count += row.skeleton->channel_count;
  }
  out.motion.first_frame = rows[0].motion->first_frame;
  out.motion.frames_per_second = rows[0].motion->frames_per_second;
  out.motion.channel_count = out.skeleton.channel_count;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Motion& own = *rows[k].motion;
    out.start.push_back(out.motion.frame_count());
    for (int i = 0; i < own.frame_count(); ++i)
      for (std::size_t j = 0; j < rows.size(); ++j) {
        const Motion& motion = *rows[j].motion;
        const int at = j == k ? i : frame_index_at(motion, i / own.frames_per_second);
        const std::span<const double> frame = motion.frame(at);
        out.motion.channels.insert(out.motion.channels.end(), frame.begin(), frame.end());
      }
  }
}

// What every picture of a strip draws from: the rows' clip and its view, the options of a
// cell, frame 0's stage (the fixed camera and the floor of every cell) and each row's colours.
struct StripStage {
  std::vector<StripRow> rows;
  StripClip clip;
  ClipOptions cell;
  std::optional<ClipView> view;
  Scene first;
  std::vector<FigureStyle> styles;
  FigureStyle ghost;  // the first row's, under the others in the overlay
};

void check_rows(std::span<const StripRow> rows, const WarpCurve* curve) {
  if (rows.size() < 2) throw InputError("a strip compares two motions or more", "motions");
  if (curve && rows.size() != 2)
    throw InputError("a warp curve is of one motion to another: it goes with two rows", "motions");
  for (const StripRow& row : rows)
    if (row.motion->frame_count() == 0)
      throw InputError(row.name + ": the motion has no frames to show", "motions");
}

// The heavy step, once: the view of every row's motion. On the heap, since the view refers
// to the clip beside it.
std::unique_ptr<StripStage> make_stage(std::span<const StripRow> rows,
                                       const StripOptions& options) {
  auto stage = std::make_unique<StripStage>();
  StripStage& s = *stage;
  s.rows.assign(rows.begin(), rows.end());
  const Skeleton& skeleton = *rows[0].skeleton;
  const bool shared = std::all_of(rows.begin(), rows.end(), [&](const StripRow& row) {
    return same_bones(skeleton, *row.skeleton);
  });
  if (shared)
    shared_clip(rows, s.clip);
  else
    merged_clip(rows, s.clip);
  s.cell = cell_clip_options(skeleton, *rows[0].motion, options);
  // The first row's up, as a scene takes it: merged figures may stand far apart.
  if (s.clip.merged && !s.cell.up) s.cell.up = up_axis(skeleton, *rows[0].motion, s.cell);
  s.view.emplace(ClipView::analyse(s.clip.skeleton, s.clip.motion, s.cell));
  s.first = s.view->stage(0);
  for (std::size_t k = 0; k < rows.size(); ++k)
    s.styles.push_back(rows[k].style.value_or(scene_style(s.cell.figure, int(k))));
  s.ghost = s.styles[0];
  s.ghost.left = s.ghost.right = s.ghost.centre =
      mix(s.styles[0].centre, Inks(s.cell.background).ink, 0.25f);
  s.ghost.opacity = options.ghost_opacity;
  return stage;
}

// The frame of the view that shows row `row` at `seconds`.
int view_frame(const StripStage& s, int row, double seconds) {
  return s.clip.start[std::size_t(row)] + frame_index_at(*s.rows[std::size_t(row)].motion, seconds);
}

bool row_on(const StripStage& s, int row, double seconds) {
  return !ended_at(*s.rows[std::size_t(row)].motion, seconds);
}

Figure row_figure(const StripStage& s, int row, double seconds, const FigureStyle& style) {
  const std::size_t k = std::size_t(row);
  return s.view->figure(s.view->pose(view_frame(s, row, seconds)), style, s.clip.first_bone[k],
                        s.clip.bone_count[k]);
}

// Row `row`'s pose at view frame `frame` alone: in a merged clip the other groups' bones sit
// at its root, inside the box of its figure, so that a camera frames it and not them.
Pose row_pose(const StripStage& s, int row, int frame) {
  Pose pose = s.view->pose(frame);
  if (!s.clip.merged) return pose;
  const std::size_t first = std::size_t(s.clip.first_bone[std::size_t(row)]);
  const std::size_t end = first + std::size_t(s.clip.bone_count[std::size_t(row)]);
  const Eigen::Vector3d root = pose.start[first];
  for (std::size_t i = 0; i < pose.tip.size(); ++i)
    if (i < first || i >= end) pose.start[i] = pose.tip[i] = root;
  return pose;
}

// A camera for one column: the view's fixed camera made to frame just the rows playing at
// `seconds`, at the view's angles, so that their figures fill the cells.
Camera framing(const StripStage& s, double seconds) {
  std::vector<Pose> poses;
  std::vector<double> grounds;
  for (int row = 0; row < int(s.rows.size()); ++row) {
    if (!row_on(s, row, seconds)) continue;
    const int frame = view_frame(s, row, seconds);
    poses.push_back(row_pose(s, row, frame));
    grounds.push_back(s.view->ground_height(frame));
  }
  if (poses.empty()) return s.first.camera;
  const ClipView& view = *s.view;
  const ClipOptions& o = view.options();
  // A fixed camera's first frame is the one framed as described (see camera.cpp's NB).
  const CameraPath path = camera_path(
      int(poses.size()), [&](int i) -> const Pose& { return poses[std::size_t(i)]; }, view.up(),
      grounds, view.figure_height(), 1.0, double(o.width) / o.height,
      view.bone_radius() * o.figure.joint_radius_scale, o.camera, view.camera_subject());
  return path.camera(0);
}

// The rows of the overlay: every one but the first over its ghost.
std::string overlay_name(const StripStage& s) {
  std::string names;
  for (std::size_t k = 1; k < s.rows.size(); ++k) names += (k > 1 ? ", " : "") + s.rows[k].name;
  return names + " over " + s.rows[0].name;
}

// An overlay cell's label: the instant (with one motion over the ghost, its frame), and the
// motions that have ended.
std::string overlay_label(const StripStage& s, double seconds) {
  const Motion& after = *s.rows[1].motion;
  if (s.rows.size() == 2)
    return row_on(s, 1, seconds) ? cell_label(after, seconds) : ended_text(after);
  std::string label = seconds_text(seconds);
  for (int row = 1; row < int(s.rows.size()); ++row)
    if (!row_on(s, row, seconds)) label += "  " + s.rows[std::size_t(row)].name + " ended";
  return label;
}

// The figures of the overlay at `seconds`: the other rows', then the first's ghost.
std::vector<Figure> overlay_figures(const StripStage& s, double seconds) {
  std::vector<Figure> figures;
  for (int row = 1; row < int(s.rows.size()); ++row)
    if (row_on(s, row, seconds))
      figures.push_back(row_figure(s, row, seconds, s.styles[std::size_t(row)]));
  if (row_on(s, 0, seconds)) figures.push_back(row_figure(s, 0, seconds, s.ghost));
  return figures;
}

// The strip's size and where its parts go.
struct StripGrid {
  int font = 12, margin = 0, title_height = 0, rows = 1, cell_height = 0;
  int grid_width = 0, plot_height = 0, width = 0, height = 0;
  int row_y(int row) const { return title_height + row * (cell_height + gap_px); }
  int column_x(int column, int cell_width) const { return margin + column * (cell_width + gap_px); }
};

StripGrid strip_grid(const StripOptions& options, int rows, bool plot) {
  StripGrid g;
  g.font = std::clamp(options.cell_height / 15, 12, 28);
  g.margin = g.font * 9;
  g.title_height = options.title.empty() ? 0 : g.font * 2;
  g.rows = options.overlay ? 1 : rows;
  g.cell_height = options.cell_height;
  g.grid_width = options.columns * options.cell_width + (options.columns - 1) * gap_px;
  // As wide as the cells: the plot's layout adapts (legend_columns_below).
  g.plot_height = plot ? plot_height_for(options.cell_height, g.grid_width, g.font) : 0;
  g.width = g.margin + g.grid_width + gap_px;
  g.height = g.row_y(g.rows) + (plot ? g.plot_height + gap_px : 0);
  if (g.width > Renderer::max_size || g.height > Renderer::max_size)
    throw InputError("the strip would be " + std::to_string(g.width) + "x" +
                     std::to_string(g.height) + " pixels, over " +
                     std::to_string(Renderer::max_size) +
                     ": use fewer columns or smaller cells (or fewer motions)");
  return g;
}

// A cell's picture with its label, pasted into the strip.
void paste_cell(Image& strip, Renderer& renderer, const Scene& scene, const std::string& label,
                int x, int y) {
  Image cell = to_image(renderer.render(scene), 3);
  draw_label(cell, label, luminance(scene.background));
  kinema::paste(strip, x, y, cell);
}

// A motion's first cell past its end: the background and the time it ended, once.
void paste_ended(Image& strip, const Motion& motion, int x, int y, const StripOptions& options,
                 const Inks& inks) {
  Image cell(options.cell_width, options.cell_height, 3);
  fill(cell, {inks.background.r, inks.background.g, inks.background.b});
  const std::string s = ended_text(motion);
  const LabelLayout layout = label_layout(options.cell_width, options.cell_height, s);
  text(cell, options.cell_width / 2, options.cell_height / 2, layout.text, layout.size_px,
       mix(inks.background, inks.ink, 0.7f), AlignX::center, AlignY::center);
  kinema::paste(strip, x, y, cell);
}

// One column of the strip at `seconds`: a cell per row, or the overlay's one. `ended` keeps
// the rows that have said so already.
void draw_column(Image& strip, Renderer& renderer, const StripStage& s, const StripGrid& g,
                 const StripOptions& options, double seconds, int x, std::vector<bool>& ended) {
  const Camera camera = options.camera == StripCamera::fixed ? s.first.camera : framing(s, seconds);
  const auto scene_at = [&](int frame, std::vector<Figure> figures) {
    Scene scene = s.view->stage(frame);
    scene.camera = camera;
    scene.ground = s.first.ground;
    scene.figures = std::move(figures);
    return scene;
  };
  const int rows = int(s.rows.size());
  if (options.overlay) {
    int shown = -1;  // whose frame the stage is of: the first playing after-row, else the first
    for (int row = rows - 1; row >= 0; --row)
      if (row_on(s, row, seconds) && (row > 0 || shown < 0)) shown = row;
    if (shown < 0) return;
    paste_cell(strip, renderer,
               scene_at(view_frame(s, shown, seconds), overlay_figures(s, seconds)),
               overlay_label(s, seconds), x, g.row_y(0));
    return;
  }
  const Inks inks(s.cell.background);
  for (int row = 0; row < rows; ++row) {
    const Motion& motion = *s.rows[std::size_t(row)].motion;
    if (row_on(s, row, seconds)) {
      const int frame = view_frame(s, row, seconds);
      paste_cell(strip, renderer,
                 scene_at(frame, {row_figure(s, row, seconds, s.styles[std::size_t(row)])}),
                 cell_label(motion, seconds), x, g.row_y(row));
    } else if (!ended[std::size_t(row)]) {
      ended[std::size_t(row)] = true;
      paste_ended(strip, motion, x, g.row_y(row), options, inks);
    }
  }
}

// The row's name at the right of the left margin, then smaller lines beneath it.
void row_label(Image& strip, const StripGrid& g, int row, const std::string& name,
               std::initializer_list<std::string> details, const Inks& inks) {
  const int small = std::max(10, g.font * 4 / 5);
  const int room = g.margin - g.font - g.font / 2;
  int y = g.row_y(row) + g.cell_height / 2;
  text(strip, g.margin - g.font, y, fit_text_middle(name, g.font, room), g.font, inks.ink,
       AlignX::right);
  for (const std::string& detail : details) {
    y += g.font * 3 / 2;
    text(strip, g.margin - g.font, y, fit_text_middle(detail, small, room), small,
         mix(inks.page, inks.ink, 0.6f), AlignX::right);
  }
}

// The overlay of several motions over the first's ghost: each one's name beside its colours,
// then what they lie over.
void overlay_legend(Image& strip, const StripGrid& g, const StripStage& s, const Inks& inks) {
  const int line = g.font * 3 / 2, swatch = g.font * 3 / 4;
  const int right = g.margin - g.font;
  const int room = g.margin - g.font - g.font / 2 - 2 * swatch - g.font / 2;
  const int lines = int(s.rows.size()) + 1;
  int y = g.row_y(0) + g.cell_height / 2 - (lines - 1) * line / 2;
  for (std::size_t k = 1; k < s.rows.size(); ++k, y += line) {
    const std::string name = fit_text_middle(s.rows[k].name, g.font, room);
    text(strip, right, y, name, g.font, inks.ink, AlignX::right);
    const int x = right - text_width(name, g.font) - g.font / 2 - 2 * swatch;
    const FigureStyle& style = s.styles[k];
    fill(strip, {style.left.r, style.left.g, style.left.b}, {x, y - swatch, x + swatch, y});
    fill(strip, {style.right.r, style.right.g, style.right.b},
         {x + swatch, y - swatch, x + 2 * swatch, y});
  }
  const int small = std::max(10, g.font * 4 / 5);
  for (const std::string& detail : {"over " + s.rows[0].name, std::string("(ghost)")}) {
    text(strip, right, y, fit_text_middle(detail, small, room), small,
         mix(inks.page, inks.ink, 0.6f), AlignX::right);
    y += line;
  }
}

void label_rows(Image& strip, const StripGrid& g, const StripStage& s,
                const StripOptions& options) {
  const Inks inks(s.cell.background);
  const auto frames_detail = [](const Motion& m) { return counted(m.frame_count(), "frame"); };
  if (!options.overlay) {
    for (std::size_t k = 0; k < s.rows.size(); ++k)
      row_label(strip, g, int(k), s.rows[k].name, {frames_detail(*s.rows[k].motion)}, inks);
  } else if (s.rows.size() == 2) {
    row_label(strip, g, 0, s.rows[1].name, {"over " + s.rows[0].name, "(ghost)"}, inks);
  } else {
    overlay_legend(strip, g, s, inks);
  }
}

// The longest of the rows' motions, in seconds.
double longest_seconds(std::span<const StripRow> rows) {
  double seconds = 0;
  for (const StripRow& row : rows) seconds = std::max(seconds, row.motion->duration_seconds());
  return seconds;
}

// The frames of a video of `seconds` at `frames_per_second`, checked before it becomes an
// integer (lround of 1e300 is undefined), with render's cap: a video as long as the warped
// motion render may make.
int video_frames(double seconds, double frames_per_second) {
  if (!(frames_per_second > 0) || !std::isfinite(frames_per_second))
    throw InputError("the video's frame rate must be a positive number");
  const double frames = std::round(seconds * frames_per_second);
  if (!(frames <= WarpCurve::max_warped_frames)) {
    std::string message = "the video would have ";
    append_number(message, frames);
    message += " frames (";
    append_number(message, seconds);
    message += " s at ";
    append_number(message, frames_per_second);
    throw InputError(message + " frames per second), more than " +
                     std::to_string(WarpCurve::max_warped_frames));
  }
  return std::max(1, int(frames));
}

// The two rows of a motion before and after a warp, in the clip's own colours.
std::array<StripRow, 2> warp_rows(const Skeleton& skeleton, const Motion& before,
                                  const Motion& after, const StripOptions& options) {
  return {StripRow{&skeleton, &before, "original", options.clip.figure},
          StripRow{&skeleton, &after, "warped", options.clip.figure}};
}

}  // namespace

bool ended_at(const Motion& motion, double seconds) {
  return seconds * motion.frames_per_second > motion.frame_count() - 1 + 0.5;
}

int frame_index_at(const Motion& motion, double seconds) {
  const long index = std::lround(seconds * motion.frames_per_second);
  return int(std::clamp<long>(index, 0, motion.frame_count() - 1));
}

std::vector<double> strip_instants(double end_seconds, int columns) {
  std::vector<double> instants;
  for (int c = 0; c < columns; ++c)
    instants.push_back(columns == 1 ? 0.0 : end_seconds * c / (columns - 1));
  return instants;
}

std::vector<double> strip_instants(const Motion& before, const Motion& after, int columns) {
  return strip_instants(std::max(before.duration_seconds(), after.duration_seconds()), columns);
}

Image render_strip(Renderer& renderer, std::span<const StripRow> rows, const WarpCurve* curve,
                   const StripOptions& options) {
  if (options.columns < 1 || options.columns > 64) throw InputError("columns must be 1 to 64");
  check_rows(rows, curve);
  const StripGrid g = strip_grid(options, int(rows.size()), curve != nullptr);
  const std::unique_ptr<StripStage> stage = make_stage(rows, options);
  const StripStage& s = *stage;
  const Inks inks(s.cell.background);
  Image strip(g.width, g.height, 3);
  fill(strip, {inks.page.r, inks.page.g, inks.page.b});
  if (g.title_height)
    text(strip, g.font / 2, g.font * 3 / 2,
         fit_text_middle(options.title, g.font, g.width - g.font), g.font, inks.ink);
  const std::vector<double> instants = strip_instants(longest_seconds(rows), options.columns);
  std::vector<bool> ended(rows.size(), false);
  for (int c = 0; c < options.columns; ++c)
    draw_column(strip, renderer, s, g, options, instants[std::size_t(c)],
                g.column_x(c, options.cell_width), ended);
  label_rows(strip, g, s, options);
  if (curve) {
    const Image plot =
        render_plot(renderer, *rows[0].motion, *rows[1].motion, *curve, instants, g.grid_width,
                    g.plot_height, g.font, inks.background, inks.ink, options.alignment.get());
    kinema::paste(strip, g.margin, g.row_y(g.rows), plot);
  }
  return strip;
}

Image render_strip(Renderer& renderer, const Skeleton& skeleton, const Motion& before,
                   const Motion& after, const WarpCurve* curve, const StripOptions& options) {
  return render_strip(renderer, warp_rows(skeleton, before, after, options), curve, options);
}

// ---------------------------------------------------------------------------------------------
// The strip as a video.

struct StripAnimation::Parts {
  std::unique_ptr<StripStage> stage;
  int font = 12, title_height = 0, plot_top = 0, plot_height = 0, cells = 1, cells_width = 0;
};

StripAnimation::StripAnimation(Renderer& renderer, const Skeleton& skeleton, const Motion& before,
                               const Motion& after, const WarpCurve* curve,
                               const StripOptions& options, double frames_per_second)
    : StripAnimation(renderer, warp_rows(skeleton, before, after, options), curve, options,
                     frames_per_second) {}

StripAnimation::StripAnimation(Renderer& renderer, std::span<const StripRow> rows,
                               const WarpCurve* curve, const StripOptions& options,
                               double frames_per_second)
    : renderer_(&renderer),
      curve_(curve),
      options_(options),
      frames_per_second_(frames_per_second),
      parts_(std::make_unique<Parts>()) {
  check_rows(rows, curve);
  frame_count_ = video_frames(longest_seconds(rows), frames_per_second);
  Parts& p = *parts_;
  p.font = std::clamp(options.cell_height / 15, 12, 28);
  p.title_height = options.title.empty() ? 0 : p.font * 2;
  p.cells = options.overlay ? 1 : int(rows.size());
  p.cells_width = p.cells * options.cell_width + (p.cells - 1) * gap_px;
  p.plot_top = p.title_height + options.cell_height + gap_px;
  p.plot_height = curve ? plot_height_for(options.cell_height * 2 / 3, p.cells_width, p.font) : 0;
  width_ = p.cells_width;
  height_ = p.plot_top + p.plot_height;
  width_ += width_ % 2, height_ += height_ % 2;  // yuv420p halves both
  if (width_ > Renderer::max_size || height_ > Renderer::max_size)
    throw InputError("the video would be " + std::to_string(width_) + "x" +
                     std::to_string(height_) + " pixels, over " +
                     std::to_string(Renderer::max_size) + ": use smaller cells");
  p.stage = make_stage(rows, options);
}

StripAnimation::~StripAnimation() = default;

Image StripAnimation::frame(int index) const {
  const Parts& p = *parts_;
  const StripStage& s = *p.stage;
  const Inks inks(s.cell.background);
  const double t = index / frames_per_second_;
  Image image(width_, height_, 3);
  fill(image, {inks.page.r, inks.page.g, inks.page.b});
  if (p.title_height)
    text(image, p.font / 2, p.font * 3 / 2,
         fit_text_middle(options_.title, p.font, width_ - p.font), p.font, inks.ink);
  const auto cell = [&](std::vector<Figure> figures, const std::string& name,
                        const std::string& label, int x) {
    Scene scene;
    scene.width = options_.cell_width;
    scene.height = options_.cell_height;
    scene.background = s.cell.background;
    scene.camera = s.first.camera;
    scene.ground = s.first.ground;
    scene.figures = std::move(figures);
    Image picture = to_image(renderer_->render(scene), 3);
    draw_label(picture, label, luminance(s.cell.background));
    const LabelLayout layout = label_layout(options_.cell_width, options_.cell_height, name);
    draw_text(picture, layout.margin_px, layout.margin_px + layout.size_px,
              fit_text_middle(name, layout.size_px, options_.cell_width - 2 * layout.margin_px),
              layout.size_px, to_rgb(inks.ink));
    kinema::paste(image, x, p.title_height, picture);
  };
  if (options_.overlay) {
    cell(overlay_figures(s, t), overlay_name(s), overlay_label(s, t), 0);
  } else {
    for (int row = 0; row < p.cells; ++row) {
      const StripRow& r = s.rows[std::size_t(row)];
      const bool on = row_on(s, row, t);
      std::vector<Figure> figures;
      if (on) figures.push_back(row_figure(s, row, t, s.styles[std::size_t(row)]));
      cell(std::move(figures), r.name, on ? cell_label(*r.motion, t) : ended_text(*r.motion),
           row * (options_.cell_width + gap_px));
    }
  }
  if (curve_) {
    const Image plot = render_plot(*renderer_, *s.rows[0].motion, *s.rows[1].motion, *curve_, {},
                                   p.cells_width, p.plot_height, p.font, s.cell.background,
                                   inks.ink, options_.alignment.get(), t);
    kinema::paste(image, 0, p.plot_top, plot);
  }
  return image;
}

}  // namespace kinema::render
