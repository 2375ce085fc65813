#include "kinema/render/strip.h"

#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "kinema/error.h"
#include "kinema/image.h"

namespace kinema::render {
namespace {

constexpr int gap_px = 4;  // between cells, rows and the plot

// The two motions one after the other: a clip of both, so that one fixed camera frames
// everything either row shows, and one floor lies under both.
Motion both_motions(const Motion& before, const Motion& after) {
  Motion both = before;
  both.channels.insert(both.channels.end(), after.channels.begin(), after.channels.end());
  return both;
}

// The azimuth that puts the camera at the side of the travel from the first root position
// to the last, so that the figure moves left to right; none when it hardly travels.
std::optional<double> side_azimuth_deg(const Skeleton& skeleton, const Motion& motion,
                                       const ClipOptions& clip) {
  const int n = motion.frame_count();
  if (n < 2) return std::nullopt;
  const Eigen::Vector3d up =
      Eigen::Vector3d::Unit(int(clip.up ? *clip.up : detect_up_axis(skeleton)));
  const double figure_height = rest_height(skeleton, up);
  if (!(figure_height > 1e-9)) return std::nullopt;
  Pose first, last;
  forward_kinematics(skeleton, motion.frame(0), first);
  forward_kinematics(skeleton, motion.frame(n - 1), last);
  Eigen::Vector3d travel = last.tip[0] - first.tip[0];
  travel -= up * up.dot(travel);
  if (travel.norm() < 0.5 * figure_height) return std::nullopt;
  // Screen right is forward × up with forward = −eye direction, so the eye direction
  // travel × up makes screen right the direction of travel.
  const Eigen::Vector3d eye = travel.normalized().cross(up);
  int k = 0;
  up.cwiseAbs().maxCoeff(&k);
  const int a1 = (k + 1) % 3, a2 = (k + 2) % 3;  // azimuth 0 along a1, 90 along a2 (camera.h)
  return std::atan2(eye[a2], eye[a1]) * 180.0 / std::numbers::pi;
}

Color mix(const Color& a, const Color& b, float t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}

void text(OIIO::ImageBuf& image, int x, int y, const std::string& s, int size, const Color& color,
          OIIO::ImageBufAlgo::TextAlignX align_x = OIIO::ImageBufAlgo::TextAlignX::Left,
          OIIO::ImageBufAlgo::TextAlignY align_y = OIIO::ImageBufAlgo::TextAlignY::Baseline) {
  const float rgb[] = {color.r, color.g, color.b};
  if (!OIIO::ImageBufAlgo::render_text(image, x, y, s, size, label_font_path, rgb, align_x,
                                       align_y)) {
    throw InputError(std::string(label_font_path) + ": " + image.geterror());
  }
}

std::string cell_label(const Motion& motion, double seconds) {
  const int index = frame_index_at(motion, seconds);
  char s[64];
  std::snprintf(s, sizeof s, "%.2f s  frame %d%s", seconds, motion.frame_number(index),
                seconds > motion.duration_seconds() + 1e-9 ? " (end)" : "");
  return s;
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

// 1, 2 or 5 times a power of ten, so that about `count` ticks cover `span`.
double tick_step(double span, int count) {
  const double raw = span / std::max(count, 1);
  const double power = std::pow(10.0, std::floor(std::log10(std::max(raw, 1e-9))));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * power >= raw) return m * power;
  return 10.0 * power;
}

struct PlotFrame {
  int left, top, width, height;  // the plotting area inside the plot image, in pixels
  double lo, hi;                 // the frame-number range of both axes
  Eigen::Vector2f at(double old_frame, double new_frame) const {
    return {float(left + (old_frame - lo) / (hi - lo) * width),
            float(top + height - (new_frame - lo) / (hi - lo) * height)};
  }
};

// The warp curve plot, drawn by the renderer (lines) and OpenImageIO (text).
OIIO::ImageBuf render_plot(Renderer& renderer, const Motion& before, const Motion& after,
                           const WarpCurve& curve, const std::vector<double>& instants, int width,
                           int height, int font, const Color& background, const Color& ink) {
  const Color faint = mix(background, ink, 0.18f);
  const Color mid = mix(background, ink, 0.45f);
  const Color curve_color{0.80f, 0.16f, 0.30f};
  const Color pin_color{0.10f, 0.10f, 0.10f};
  const int first = before.first_frame;
  const double last_old = before.frame_number(before.frame_count() - 1);
  const double last_new = after.frame_number(after.frame_count() - 1);
  PlotFrame f{font * 5,          font * 2,      width - font * 5 - font * 14,
              height - font * 5, double(first), std::max({last_old, last_new, double(first + 1)})};

  Scene scene;
  scene.width = width;
  scene.height = height;
  scene.background = background;
  const double step = tick_step(f.hi - f.lo, 8);
  for (double v = std::ceil(f.lo / step) * step; v <= f.hi + 1e-9; v += step) {
    scene.lines.push_back({{f.at(v, f.lo), f.at(v, f.hi)}, faint, 1.0f});
    scene.lines.push_back({{f.at(f.lo, v), f.at(f.hi, v)}, faint, 1.0f});
  }
  scene.lines.push_back({{f.at(f.lo, f.hi), f.at(f.lo, f.lo), f.at(f.hi, f.lo)}, mid, 1.5f});
  // The identity, dashed: where a frame would land without the warp.
  const Eigen::Vector2f a = f.at(f.lo, f.lo), b = f.at(f.hi, f.hi);
  const float length = (b - a).norm(), dash = 8.0f;
  for (float s = 0; s < length; s += 2 * dash)
    scene.lines.push_back(
        {{a + (b - a) * (s / length), a + (b - a) * (std::min(s + dash, length) / length)},
         mid,
         1.5f});
  Polyline2D warp{{}, curve_color, 2.5f};
  for (const WarpKnot& k : curve.knots())
    warp.points.push_back(f.at(first + k.old_frame, first + k.new_frame));
  scene.lines.push_back(warp);
  // Where the columns sample the curve: the pose the bottom row shows at each instant.
  for (double t : instants) {
    const int n = frame_index_at(after, t);
    const Eigen::Vector2f p = f.at(first + curve.old_frame_at(n), after.frame_number(n));
    scene.lines.push_back(circle(p.x(), p.y(), 3.0f, curve_color, 2.0f));
  }
  for (const WarpKnot& k : curve.knots()) {
    if (!k.pinned) continue;
    const Eigen::Vector2f p = f.at(first + k.old_frame, first + k.new_frame);
    const float r = 6.0f;
    scene.lines.push_back({{{p.x() - r, p.y()},
                            {p.x(), p.y() - r},
                            {p.x() + r, p.y()},
                            {p.x(), p.y() + r},
                            {p.x() - r, p.y()}},
                           pin_color,
                           2.0f});
  }
  OIIO::ImageBuf plot = to_image_buf(renderer.render(scene), 3);

  using AlignX = OIIO::ImageBufAlgo::TextAlignX;
  using AlignY = OIIO::ImageBufAlgo::TextAlignY;
  const int small = std::max(10, font * 4 / 5);
  for (double v = std::ceil(f.lo / step) * step; v <= f.hi + 1e-9; v += step) {
    char s[32];
    std::snprintf(s, sizeof s, "%g", v);
    const Eigen::Vector2f x = f.at(v, f.lo), y = f.at(f.lo, v);
    text(plot, int(x.x()), int(x.y()) + small + 4, s, small, mid, AlignX::Center);
    text(plot, int(y.x()) - 6, int(y.y()) + small / 3, s, small, mid, AlignX::Right);
  }
  text(plot, f.left + f.width / 2, height - font / 3, "old frame (original)", font, ink,
       AlignX::Center);
  text(plot, f.left - font * 4, f.top - font * 2 / 3, "new frame (warped)", font, ink);
  for (const WarpKnot& k : curve.knots()) {
    if (!k.pinned) continue;
    const Eigen::Vector2f p = f.at(first + k.old_frame, first + k.new_frame);
    char s[48];  // as the pin is written on the command line, OLD:NEW
    std::snprintf(s, sizeof s, "%g:%g", first + k.old_frame, first + k.new_frame);
    text(plot, int(p.x()) + 9, int(p.y()) - 6, s, small, pin_color);
  }
  // Legend, right of the plot.
  const int lx = f.left + f.width + font * 2;
  int ly = f.top + font;
  const auto legend = [&](const std::string& s, const Color& c) {
    text(plot, lx + font * 2, ly, s, small, ink, AlignX::Left, AlignY::Baseline);
    const float row[] = {c.r, c.g, c.b};
    OIIO::ImageBufAlgo::fill(
        plot, row, OIIO::ROI(lx, lx + font * 3 / 2, ly - small / 2 - 1, ly - small / 2 + 2));
    ly += font * 3 / 2;
  };
  legend("warp curve", curve_color);
  legend("identity (dashed)", mid);
  legend("pins (diamonds)", pin_color);
  legend("columns (dots)", curve_color);
  return plot;
}

}  // namespace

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

OIIO::ImageBuf render_strip(Renderer& renderer, const Skeleton& skeleton, const Motion& before,
                            const Motion& after, const WarpCurve* curve,
                            const StripOptions& options) {
  if (options.columns < 1 || options.columns > 64) throw InputError("columns must be 1 to 64");
  ClipOptions clip = options.clip;
  clip.width = options.cell_width;
  clip.height = options.cell_height;
  clip.camera.mode = CameraMode::fixed;
  clip.label = false;
  clip.transparent = false;
  if (!clip.camera.azimuth_deg) clip.camera.azimuth_deg = side_azimuth_deg(skeleton, before, clip);
  // One view of both motions, one after the other, so that one fixed camera frames every
  // cell of either row and one floor lies under both. Frame b of `before` is its frame b,
  // frame a of `after` its frame after_start + a. Every cell takes frame 0's camera: the
  // fixed camera's target at later frames is not quite frame 0's (camera_path).
  const Motion both = both_motions(before, after);
  const ClipView view = ClipView::analyse(skeleton, both, clip);
  const Scene frame_scene = view.scene(0);
  const int after_start = before.frame_count();

  const std::vector<double> instants = strip_instants(before, after, options.columns);
  const Color background = clip.background;
  const bool dark = luminance(background) < 0.45;
  const Color ink = dark ? Color{0.93f, 0.93f, 0.93f} : Color{0.12f, 0.12f, 0.13f};
  const Color page = mix(background, ink, 0.08f);
  const int font = std::clamp(options.cell_height / 15, 12, 28);
  const int margin = font * 9;
  const int title_height = options.title.empty() ? 0 : font * 2;
  const int rows = options.overlay ? 1 : 2;
  const int grid_width = options.columns * options.cell_width + (options.columns - 1) * gap_px;
  const int plot_height = curve ? std::max(font * 12, options.cell_height) : 0;
  // Few or narrow columns still leave the plot (its axes, legend) and the title room.
  const int plot_width = curve ? std::max(grid_width, font * 48) : 0;
  const int title_width =
      options.title.empty()
          ? 0
          : OIIO::ImageBufAlgo::text_size(options.title, font, label_font_path).width();
  const int width = margin + std::max({grid_width, plot_width, title_width}) + gap_px;
  const int height =
      title_height + rows * (options.cell_height + gap_px) + (curve ? plot_height + gap_px : 0);
  if (width > Renderer::max_size || height > Renderer::max_size)
    throw InputError("the strip would be " + std::to_string(width) + "x" + std::to_string(height) +
                     " pixels, over " + std::to_string(Renderer::max_size) +
                     ": fewer columns or smaller cells would fit");

  OIIO::ImageBuf strip(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::UINT8));
  const float page_rgb[] = {page.r, page.g, page.b};
  OIIO::ImageBufAlgo::fill(strip, page_rgb);
  if (title_height) text(strip, margin, font * 3 / 2, options.title, font, ink);

  FigureStyle ghost_style = clip.figure;
  ghost_style.left = ghost_style.right = ghost_style.centre = mix(clip.figure.centre, ink, 0.25f);
  ghost_style.opacity = options.ghost_opacity;

  const auto paste = [&](const Scene& scene, const std::string& label, int x, int y) {
    OIIO::ImageBuf cell = to_image_buf(renderer.render(scene), 3);
    draw_label(cell, label, luminance(background));
    OIIO::ImageBufAlgo::paste(strip, x, y, 0, 0, cell);
  };
  const auto row_label = [&](int row, const std::string& name, const std::string& detail) {
    const int y = title_height + row * (options.cell_height + gap_px) + options.cell_height / 2;
    text(strip, margin - font, y, name, font, ink, OIIO::ImageBufAlgo::TextAlignX::Right);
    text(strip, margin - font, y + font * 3 / 2, detail, std::max(10, font * 4 / 5),
         mix(page, ink, 0.6f), OIIO::ImageBufAlgo::TextAlignX::Right);
  };
  const auto frames_detail = [](const Motion& m) {
    char s[64];
    std::snprintf(s, sizeof s, "%d frames", m.frame_count());
    return std::string(s);
  };

  for (int c = 0; c < options.columns; ++c) {
    const double t = instants[std::size_t(c)];
    const int x = margin + c * (options.cell_width + gap_px);
    const int b = frame_index_at(before, t), a = frame_index_at(after, t);
    Scene after_scene = view.scene(after_start + a);
    after_scene.camera = frame_scene.camera;
    after_scene.ground = frame_scene.ground;
    if (options.overlay) {
      after_scene.figures.push_back(view.figure(b, ghost_style));
      paste(after_scene, cell_label(after, t), x, title_height);
      continue;
    }
    Scene before_scene = view.scene(b);
    before_scene.camera = frame_scene.camera;
    before_scene.ground = frame_scene.ground;
    paste(before_scene, cell_label(before, t), x, title_height);
    paste(after_scene, cell_label(after, t), x, title_height + options.cell_height + gap_px);
  }
  if (options.overlay) {
    row_label(0, options.after_name, "over " + options.before_name + " (ghost)");
  } else {
    row_label(0, options.before_name, frames_detail(before));
    row_label(1, options.after_name, frames_detail(after));
  }
  if (curve) {
    const OIIO::ImageBuf plot = render_plot(renderer, before, after, *curve, instants, plot_width,
                                            plot_height, font, background, ink);
    OIIO::ImageBufAlgo::paste(strip, margin, title_height + rows * (options.cell_height + gap_px),
                              0, 0, plot);
  }
  return strip;
}

}  // namespace kinema::render
