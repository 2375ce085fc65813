#include "kinema/render/strip.h"

#include <algorithm>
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

// The two motions one after the other: a clip of both, so that one view holds every pose
// either row shows, and one floor lies under both.
Motion both_motions(const Motion& before, const Motion& after) {
  Motion both = before;
  both.channels.insert(both.channels.end(), after.channels.begin(), after.channels.end());
  return both;
}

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

// The warp curve plot, drawn by the renderer (lines) and draw_text (text). With a
// `cursor` (seconds), a vertical line and a dot mark that instant on the curve.
Image render_plot(Renderer& renderer, const Motion& before, const Motion& after,
                  const WarpCurve& curve, const std::vector<double>& instants, int width,
                  int height, int font, const Color& background, const Color& ink,
                  const StripAlignment* alignment, std::optional<double> cursor = std::nullopt) {
  const Color faint = mix(background, ink, 0.18f);
  const Color mid = mix(background, ink, 0.45f);
  const Color curve_color{0.80f, 0.16f, 0.30f};
  const Color pin_color{0.10f, 0.10f, 0.10f};
  const PlotAxes axes = plot_axes(before, after, alignment);
  const double lo = std::min(axes.old_value(0), axes.new_value(0));
  const int old_frames = alignment ? alignment->motion_frames : before.frame_count();
  const double hi =
      std::max({axes.old_value(old_frames - 1), axes.new_value(after.frame_count() - 1),
                lo + (axes.seconds ? 0.1 : 1.0)});
  const int columns_below = legend_columns_below(width, font);
  const bool right = columns_below == 0;
  const PlotMargins margins = plot_margins(width, font);
  PlotFrame f{font * margins.left,
              font * 2,
              width - font * (margins.left + margins.right),
              height - font * 5 - legend_room_below(width, font),
              lo,
              hi};

  Scene scene;
  scene.width = width;
  scene.height = height;
  scene.background = background;
  scene.transparent = alignment != nullptr;  // laid over the heat map
  // About one tick per five text heights along each axis (nice_step(2 L) lies in
  // (0.8 L, 2 L]), and at least two ticks on an axis with room for two numbers.
  const auto tick_step = [&](int pixels) {
    const double range = f.hi - f.lo;
    const int room = pixels / (font * 5);  // numbers that fit
    return nice_step(room >= 2 ? std::min(2.0 * range / room, range / 2.0) : range);
  };
  const double x_step = tick_step(f.width), y_step = tick_step(f.height);
  const auto ticks = [&](double step, const auto& each) {
    for (double v = std::ceil(f.lo / step) * step; v <= f.hi + 1e-9; v += step) each(v);
  };
  ticks(x_step, [&](double v) {
    scene.lines.push_back({{f.at(v, f.lo), f.at(v, f.hi)}, faint, 1.0f});
  });
  ticks(y_step, [&](double v) {
    scene.lines.push_back({{f.at(f.lo, v), f.at(f.hi, v)}, faint, 1.0f});
  });
  scene.lines.push_back({{f.at(f.lo, f.hi), f.at(f.lo, f.lo), f.at(f.hi, f.lo)}, mid, 1.5f});
  // The identity, dashed: where a frame would land without the warp.
  const Eigen::Vector2f a = f.at(f.lo, f.lo), b = f.at(f.hi, f.hi);
  const float length = (b - a).norm(), dash = 8.0f;
  for (float s = 0; s < length; s += 2 * dash)
    scene.lines.push_back(
        {{a + (b - a) * (s / length), a + (b - a) * (std::min(s + dash, length) / length)},
         mid,
         1.5f});
  if (alignment) {
    // The DTW's staircase, thin, under the curve made of it.
    Polyline2D path{{}, mix(ink, curve_color, 0.35f), 1.0f};
    const double common = alignment->common_frames_per_second;
    for (const auto& [i, j] : alignment->path)
      path.points.push_back(f.at(axes.old_value(j * axes.old_rate / common),
                                 axes.new_value(i * axes.new_rate / common)));
    scene.lines.push_back(path);
  }
  Polyline2D warp{{}, curve_color, 2.5f};
  for (const WarpKnot& k : curve.knots())
    warp.points.push_back(f.at(axes.old_value(k.old_frame), axes.new_value(k.new_frame)));
  scene.lines.push_back(warp);
  // Where the columns sample the curve: the pose the bottom row shows at each instant.
  for (double t : instants) {
    if (ended_at(after, t)) continue;
    const int n = frame_index_at(after, t);
    const Eigen::Vector2f p = f.at(axes.old_value(curve.old_frame_at(n)), axes.new_value(n));
    scene.lines.push_back(circle(p.x(), p.y(), 3.0f, curve_color, 2.0f));
  }
  for (const WarpKnot& k : curve.knots()) {
    if (!k.pinned) continue;
    const Eigen::Vector2f p = f.at(axes.old_value(k.old_frame), axes.new_value(k.new_frame));
    const float r = 6.0f;
    scene.lines.push_back({{{p.x() - r, p.y()},
                            {p.x(), p.y() - r},
                            {p.x() + r, p.y()},
                            {p.x(), p.y() + r},
                            {p.x() - r, p.y()}},
                           pin_color,
                           2.0f});
  }
  if (cursor) {
    const double n = std::min(*cursor * after.frames_per_second, double(after.frame_count() - 1));
    const Eigen::Vector2f p = f.at(axes.old_value(curve.old_frame_at(n)), axes.new_value(n));
    scene.lines.push_back({{{p.x(), float(f.top)}, {p.x(), float(f.top + f.height)}}, ink, 1.5f});
    scene.lines.push_back(circle(p.x(), p.y(), 5.0f, ink, 2.5f));
  }
  const Pixels& pixels = renderer.render(scene);
  Image plot = to_image(pixels, 3);
  if (alignment) {
    const Image lines = to_image(pixels, 4);
    fill(plot, {background.r, background.g, background.b});
    paint_heat_map(plot, *alignment, axes, f.left, f.top, f.width, f.height, f.lo, f.hi);
    composite(plot, lines);
  }

  const int small = std::max(10, font * 4 / 5);
  const auto tick_text = [](double v) {
    char s[32];
    std::snprintf(s, sizeof s, "%g", std::abs(v) < 1e-9 ? 0.0 : v);
    return std::string(s);
  };
  ticks(x_step, [&](double v) {
    const Eigen::Vector2f x = f.at(v, f.lo);
    text(plot, int(x.x()), int(x.y()) + small + 4, tick_text(v), small, mid, AlignX::center);
  });
  ticks(y_step, [&](double v) {
    const Eigen::Vector2f y = f.at(f.lo, v);
    text(plot, int(y.x()) - 6, int(y.y()) + small / 3, tick_text(v), small, mid, AlignX::right);
  });
  const std::string x_title = alignment ? (axes.seconds ? "motion (s)" : "motion frame")
                                        : (axes.seconds ? "original (s)" : "old frame (original)");
  const std::string y_title = alignment ? (axes.seconds ? "reference (s)" : "reference frame")
                                        : (axes.seconds ? "warped (s)" : "new frame (warped)");
  text(plot, f.left + f.width / 2, f.top + f.height + font * 3 - font / 3,
       fit_text_middle(x_title, font, width), font, ink, AlignX::center);
  text(plot, std::max(2, f.left - font * 4), f.top - font * 2 / 3,
       fit_text_middle(y_title, font, width - 4), font, ink);
  for (const WarpKnot& k : curve.knots()) {
    if (!k.pinned) continue;
    const Eigen::Vector2f p = f.at(axes.old_value(k.old_frame), axes.new_value(k.new_frame));
    char s[48];  // as the pin is written on the command line, OLD:NEW
    std::snprintf(s, sizeof s, "%g:%g", axes.old_first + k.old_frame, axes.first + k.new_frame);
    text(plot, int(p.x()) + 9, int(p.y()) - 6, s, small, pin_color);
  }
  // Legend, right of the plot, or beneath it in columns_below columns.
  int entry = 0;
  const auto legend = [&](const std::string& s, const Color& c) {
    const int column = right ? 0 : entry % columns_below;
    const int row = right ? entry : entry / columns_below;
    const int lx = right ? f.left + f.width + font * 2 : font / 2 + column * (width / 2);
    const int ly = right ? f.top + font + row * font * 3 / 2
                         : f.top + f.height + font * 5 + row * font * 3 / 2;
    text(plot, lx + font * 2, ly, s, small, ink, AlignX::left, AlignY::baseline);
    fill(plot, {c.r, c.g, c.b}, {lx, ly - small / 2 - 1, lx + font * 3 / 2, ly - small / 2 + 2});
    ++entry;
  };
  legend(columns_below == 1 ? "curve" : "warp curve", curve_color);
  legend(right ? "identity (dashed)" : "identity", mid);
  if (alignment) {
    legend(right ? "DTW path (light: alike)" : "DTW path", mix(ink, curve_color, 0.35f));
  } else {
    legend(right ? "pins (diamonds)" : "pins", pin_color);
  }
  legend(right ? "columns (dots)" : "columns", curve_color);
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

// A camera for one column: the view's fixed camera made to frame just `frames` (indices
// into the view's clip), at the view's angles, so that the figures fill the cell.
Camera framing(const ClipView& view, const std::vector<int>& frames) {
  std::vector<Pose> poses;
  std::vector<double> grounds;
  for (int f : frames) {
    poses.push_back(view.pose(f));
    grounds.push_back(view.ground_height(f));
  }
  const ClipOptions& o = view.options();
  // A fixed camera's first frame is the one framed as described (see camera.cpp's NB).
  const CameraPath path = camera_path(
      int(frames.size()), [&](int i) -> const Pose& { return poses[std::size_t(i)]; }, view.up(),
      grounds, view.figure_height(), 1.0, double(o.width) / o.height,
      view.bone_radius() * o.figure.joint_radius_scale, o.camera, view.camera_subject());
  return path.camera(0);
}

}  // namespace

bool ended_at(const Motion& motion, double seconds) {
  return seconds * motion.frames_per_second > motion.frame_count() - 1 + 0.5;
}

int frame_index_at(const Motion& motion, double seconds) {
  const long index = std::lround(seconds * motion.frames_per_second);
  return int(std::clamp<long>(index, 0, motion.frame_count() - 1));
}

std::vector<double> strip_instants(const Motion& before, const Motion& after, int columns) {
  const double end = std::max(before.duration_seconds(), after.duration_seconds());
  std::vector<double> instants;
  for (int c = 0; c < columns; ++c)
    instants.push_back(columns == 1 ? 0.0 : end * c / (columns - 1));
  return instants;
}

Image render_strip(Renderer& renderer, const Skeleton& skeleton, const Motion& before,
                   const Motion& after, const WarpCurve* curve, const StripOptions& options) {
  if (options.columns < 1 || options.columns > 64) throw InputError("columns must be 1 to 64");
  const ClipOptions clip = cell_clip_options(skeleton, before, options);
  // One view of both motions, one after the other, so that one floor lies under both and a
  // camera can frame any of their poses. Frame b of `before` is its frame b, frame a of
  // `after` its frame after_start + a. The fixed camera takes frame 0's camera, which every
  // frame of a fixed camera_path shares.
  const Motion both = both_motions(before, after);
  const ClipView view = ClipView::analyse(skeleton, both, clip);
  const Scene frame_scene = view.scene(0);
  const int after_start = before.frame_count();

  const std::vector<double> instants = strip_instants(before, after, options.columns);
  const Inks inks(clip.background);
  const Color &background = inks.background, &ink = inks.ink, &page = inks.page;
  const int font = std::clamp(options.cell_height / 15, 12, 28);
  const int margin = font * 9;
  const int title_height = options.title.empty() ? 0 : font * 2;
  const int rows = options.overlay ? 1 : 2;
  const int grid_width = options.columns * options.cell_width + (options.columns - 1) * gap_px;
  // As wide as the cells: the plot's layout adapts (legend_columns_below).
  const int plot_width = grid_width;
  const int plot_height = curve ? plot_height_for(options.cell_height, plot_width, font) : 0;
  const int width = margin + grid_width + gap_px;
  const int height =
      title_height + rows * (options.cell_height + gap_px) + (curve ? plot_height + gap_px : 0);
  if (width > Renderer::max_size || height > Renderer::max_size)
    throw InputError("the strip would be " + std::to_string(width) + "x" + std::to_string(height) +
                     " pixels, over " + std::to_string(Renderer::max_size) +
                     ": use fewer columns or smaller cells");

  Image strip(width, height, 3);
  fill(strip, {page.r, page.g, page.b});
  if (title_height)
    text(strip, font / 2, font * 3 / 2, fit_text_middle(options.title, font, width - font), font,
         ink);

  FigureStyle ghost_style = clip.figure;
  ghost_style.left = ghost_style.right = ghost_style.centre = mix(clip.figure.centre, ink, 0.25f);
  ghost_style.opacity = options.ghost_opacity;

  const auto paste = [&](const Scene& scene, const std::string& label, int x, int y) {
    Image cell = to_image(renderer.render(scene), 3);
    draw_label(cell, label, luminance(background));
    kinema::paste(strip, x, y, cell);
  };
  // A motion's first cell past its end: the background and the time it ended, once.
  const auto ended_cell = [&](const Motion& motion, int x, int y) {
    Image cell(options.cell_width, options.cell_height, 3);
    fill(cell, {background.r, background.g, background.b});
    const std::string s = ended_text(motion);
    const LabelLayout layout = label_layout(options.cell_width, options.cell_height, s);
    text(cell, options.cell_width / 2, options.cell_height / 2, layout.text, layout.size_px,
         mix(background, ink, 0.7f), AlignX::center, AlignY::center);
    kinema::paste(strip, x, y, cell);
  };
  const int small = std::max(10, font * 4 / 5);
  const int title_room = margin - font - font / 2;
  // The row's name, then one or more smaller lines beneath it.
  const auto row_label = [&](int row, const std::string& name,
                             std::initializer_list<std::string> details) {
    int y = title_height + row * (options.cell_height + gap_px) + options.cell_height / 2;
    text(strip, margin - font, y, fit_text_middle(name, font, title_room), font, ink,
         AlignX::right);
    for (const std::string& detail : details) {
      y += font * 3 / 2;
      text(strip, margin - font, y, fit_text_middle(detail, small, title_room), small,
           mix(page, ink, 0.6f), AlignX::right);
    }
  };
  const auto frames_detail = [](const Motion& m) { return counted(m.frame_count(), "frame"); };

  bool before_ended = false, after_ended = false;  // said so already
  for (int c = 0; c < options.columns; ++c) {
    const double t = instants[std::size_t(c)];
    const int x = margin + c * (options.cell_width + gap_px);
    const int b = frame_index_at(before, t), a = frame_index_at(after, t);
    const bool b_on = !ended_at(before, t), a_on = !ended_at(after, t);
    std::vector<int> shown;
    if (b_on) shown.push_back(b);
    if (a_on) shown.push_back(after_start + a);
    const Camera camera = options.camera == StripCamera::fixed || shown.empty()
                              ? frame_scene.camera
                              : framing(view, shown);
    const auto scene_at = [&](int frame) {
      Scene scene = view.scene(frame);
      scene.camera = camera;
      scene.ground = frame_scene.ground;
      return scene;
    };
    if (options.overlay) {
      if (!a_on && !b_on) continue;
      Scene scene = scene_at(a_on ? after_start + a : b);
      if (!a_on) scene.figures.clear();
      if (b_on) scene.figures.push_back(view.figure(b, ghost_style));
      paste(scene, a_on ? cell_label(after, t) : ended_text(after), x, title_height);
      continue;
    }
    const int y_after = title_height + options.cell_height + gap_px;
    if (b_on)
      paste(scene_at(b), cell_label(before, t), x, title_height);
    else if (!std::exchange(before_ended, true))
      ended_cell(before, x, title_height);
    if (a_on)
      paste(scene_at(after_start + a), cell_label(after, t), x, y_after);
    else if (!std::exchange(after_ended, true))
      ended_cell(after, x, y_after);
  }
  if (options.overlay) {
    row_label(0, options.after_name, {"over " + options.before_name, "(ghost)"});
  } else {
    row_label(0, options.before_name, {frames_detail(before)});
    row_label(1, options.after_name, {frames_detail(after)});
  }
  if (curve) {
    const Image plot = render_plot(renderer, before, after, *curve, instants, plot_width,
                                   plot_height, font, background, ink, options.alignment.get());
    kinema::paste(strip, margin, title_height + rows * (options.cell_height + gap_px), plot);
  }
  return strip;
}

// ---------------------------------------------------------------------------------------------
// The strip as a video.

struct StripAnimation::Parts {
  Motion both;
  ClipOptions clip;
  std::optional<ClipView> view;
  Camera camera;
  std::optional<Ground> ground;
  FigureStyle ghost_style;
  int font = 12, title_height = 0, plot_top = 0, plot_height = 0, after_x = 0;
};

StripAnimation::StripAnimation(Renderer& renderer, const Skeleton& skeleton, const Motion& before,
                               const Motion& after, const WarpCurve* curve,
                               const StripOptions& options, double frames_per_second)
    : renderer_(&renderer),
      before_(&before),
      after_(&after),
      curve_(curve),
      options_(options),
      frames_per_second_(frames_per_second),
      parts_(std::make_unique<Parts>()) {
  if (!(frames_per_second > 0) || !std::isfinite(frames_per_second))
    throw InputError("the video's frame rate must be a positive number");
  Parts& p = *parts_;
  p.both = both_motions(before, after);
  p.clip = cell_clip_options(skeleton, before, options);
  p.view.emplace(ClipView::analyse(skeleton, p.both, p.clip));
  const Scene first = p.view->scene(0);
  p.camera = first.camera;
  p.ground = first.ground;
  p.ghost_style = p.clip.figure;
  p.ghost_style.left = p.ghost_style.right = p.ghost_style.centre =
      mix(p.clip.figure.centre, Inks(p.clip.background).ink, 0.25f);
  p.ghost_style.opacity = options.ghost_opacity;

  const double seconds = std::max(before.duration_seconds(), after.duration_seconds());
  // Checked before it becomes an integer (lround of 1e300 is undefined), with render's cap:
  // a video as long as the warped motion render may make.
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
  frame_count_ = std::max(1, int(frames));
  p.font = std::clamp(options.cell_height / 15, 12, 28);
  p.title_height = options.title.empty() ? 0 : p.font * 2;
  const int cells = options.overlay ? 1 : 2;
  const int cells_width = cells * options.cell_width + (cells - 1) * gap_px;
  p.after_x = options.cell_width + gap_px;
  p.plot_top = p.title_height + options.cell_height + gap_px;
  p.plot_height = curve ? plot_height_for(options.cell_height * 2 / 3, cells_width, p.font) : 0;
  width_ = cells_width;
  height_ = p.plot_top + p.plot_height;
  width_ += width_ % 2, height_ += height_ % 2;  // yuv420p halves both
  if (width_ > Renderer::max_size || height_ > Renderer::max_size)
    throw InputError("the video would be " + std::to_string(width_) + "x" +
                     std::to_string(height_) + " pixels, over " +
                     std::to_string(Renderer::max_size) + ": use smaller cells");
}

StripAnimation::~StripAnimation() = default;

Image StripAnimation::frame(int index) const {
  const Parts& p = *parts_;
  const Motion &before = *before_, &after = *after_;
  const Inks inks(p.clip.background);
  const double t = index / frames_per_second_;
  const int after_start = before.frame_count();
  Image image(width_, height_, 3);
  fill(image, {inks.page.r, inks.page.g, inks.page.b});
  if (p.title_height)
    text(image, p.font / 2, p.font * 3 / 2,
         fit_text_middle(options_.title, p.font, width_ - p.font), p.font, inks.ink);

  const bool b_on = !ended_at(before, t), a_on = !ended_at(after, t);
  const int b = frame_index_at(before, t), a = after_start + frame_index_at(after, t);
  const auto cell = [&](std::vector<Figure> figures, const std::string& name,
                        const std::string& label, int x) {
    Scene scene;
    scene.width = options_.cell_width;
    scene.height = options_.cell_height;
    scene.background = p.clip.background;
    scene.camera = p.camera;
    scene.ground = p.ground;
    scene.figures = std::move(figures);
    Image picture = to_image(renderer_->render(scene), 3);
    draw_label(picture, label, luminance(p.clip.background));
    const LabelLayout layout = label_layout(options_.cell_width, options_.cell_height, name);
    draw_text(picture, layout.margin_px, layout.margin_px + layout.size_px,
              fit_text_middle(name, layout.size_px, options_.cell_width - 2 * layout.margin_px),
              layout.size_px, to_rgb(inks.ink));
    kinema::paste(image, x, p.title_height, picture);
  };
  const auto figures = [&](bool on, int frame) {
    return on ? std::vector<Figure>{p.view->figure(frame, p.clip.figure)} : std::vector<Figure>{};
  };
  const auto label = [&](bool on, const Motion& m) {
    return on ? cell_label(m, t) : ended_text(m);
  };
  if (options_.overlay) {
    std::vector<Figure> both = figures(a_on, a);
    if (b_on) both.push_back(p.view->figure(b, p.ghost_style));
    cell(std::move(both), options_.after_name + " over " + options_.before_name, label(a_on, after),
         0);
  } else {
    cell(figures(b_on, b), options_.before_name, label(b_on, before), 0);
    cell(figures(a_on, a), options_.after_name, label(a_on, after), p.after_x);
  }
  if (curve_) {
    const int cells = options_.overlay ? 1 : 2;
    const int plot_width = cells * options_.cell_width + (cells - 1) * gap_px;
    const Image plot =
        render_plot(*renderer_, before, after, *curve_, {}, plot_width, p.plot_height, p.font,
                    p.clip.background, inks.ink, options_.alignment.get(), t);
    kinema::paste(image, 0, p.plot_top, plot);
  }
  return image;
}

}  // namespace kinema::render
