// What the renderer draws: a plain description of one picture, built fresh for every
// frame by the caller (see clip_view.h) and handed to Renderer::render. It holds no GL state,
// so a strip or an overlay can combine figures from different motions freely.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/image/color.h"

namespace kinema::render {

// A colour as written in `#rrggbb`: sRGB-encoded components in 0..1 (kinema/image/color.h says
// which space each buffer holds).
struct Color {
  float r = 0, g = 0, b = 0;
  friend bool operator==(const Color&, const Color&) = default;
};

// "#rrggbb", "#rgb" or a name (white, black, grey/gray, lightgrey, darkgrey, red, green,
// blue, orange, yellow, cyan, magenta, navy, teal, ivory, cream, charcoal, sky). Throws
// InputError naming the text otherwise.
Color parse_color(std::string_view text);
// "#rrggbb": the colour as parse_color reads it back (each component rounded to 8 bits).
std::string to_hex(const Color& color);
double luminance(const Color& color);  // relative luminance, 0..1, of the decoded colour
// `a` moved the fraction `t` of the way to `b`, in encoded values (tints for text, grids,
// ghosts and joints: shades chosen by eye, not light added up).
inline Color mix(const Color& a, const Color& b, float t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}
// As the Rgb of color.h, for drawing text (image.h).
inline Rgb to_rgb(const Color& c) { return {c.r, c.g, c.b}; }

// A capsule: a cylinder between two points with hemispherical caps. A joint is a capsule
// whose two ends coincide (a sphere).
struct Capsule {
  Eigen::Vector3f start = Eigen::Vector3f::Zero();
  Eigen::Vector3f end = Eigen::Vector3f::Zero();
  float radius = 1.0f;
  Color color;
};

// One figure: its capsules and how opaque it is (1: solid; less: a ghost drawn over the
// solid figures, only its front-most surface blended). A figure that casts no shadow (a
// video's trail, trail.h) leaves the floor's shadows as the bodies alone make them.
struct Figure {
  std::vector<Capsule> capsules;
  float opacity = 1.0f;
  bool casts_shadow = true;
};

// The background of every picture unless asked otherwise: #f3f2ee, a warm light grey.
inline constexpr Color default_background{243 / 255.0f, 242 / 255.0f, 238 / 255.0f};

// A camera in world units: a pinhole (perspective) or, with `ortho_height`, parallel rays.
// Looks from `eye` at `target`, `up` pointing up on screen.
struct Camera {
  Eigen::Vector3d eye{0, 0, 5};
  Eigen::Vector3d target{0, 0, 0};
  // The world's up: the sky's light comes from it without a ground. Up on screen too,
  // made perpendicular to the view, unless `screen_up` says otherwise.
  Eigen::Vector3d up{0, 1, 0};
  // Up on screen, when the view may run along `up` (a view from straight above has no
  // screen up of its own): perpendicular to the view.
  std::optional<Eigen::Vector3d> screen_up;
  double fov_y_deg = 40.0;  // perspective
  // > 0: orthographic, the view this many world units high at any depth (fov_y_deg unused).
  double ortho_height = 0.0;
  double near_distance = 0.1;
  double far_distance = 1000.0;
};

// The ground: a plane through `centre` with normal `up`, drawn as grid lines every
// `grid_spacing` that fade out towards `fade_radius` from `centre`, and a soft shadow of
// every figure cast straight down onto it.
struct Ground {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d up{0, 1, 0};
  double grid_spacing = 1.0;
  double fade_radius = 10.0;
  Color line_color{0.45f, 0.47f, 0.50f};
  float shadow_strength = 0.6f;  // darkness of the shadow under a body touching the ground
};

// A 2-D polyline over the finished 3-D picture (plots, guides), in pixels with the origin
// at the top-left corner.
struct Polyline2D {
  std::vector<Eigen::Vector2f> points;
  Color color;
  float width_px = 2.0f;
};

struct Scene {
  int width = 640;
  int height = 480;
  Color background = default_background;
  bool transparent = false;  // background alpha 0; the figure and ground keep theirs
  Camera camera;
  std::optional<Ground> ground;
  std::vector<Figure> figures;
  std::vector<Polyline2D> lines;
};

}  // namespace kinema::render
