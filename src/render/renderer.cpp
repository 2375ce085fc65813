#include "kinema/render/renderer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <optional>

#include "context.h"
#include "framebuffer.h"
#include "gl.h"
#include "kinema/base/error.h"
#include "shader.h"

// How a frame is drawn, at one sample per pixel: multisampling multiplied llvmpipe's cost
// of every pass (bench/RESULTS.md, "One sample per pixel"), so edges are anti-aliased in the
// shaders: the grid's lines from their screen-space width (fwidth), and the capsules,
// ray-cast in screen-aligned rectangles, from the distance of each pixel's ray to the
// capsule (shaders/figure.frag.glsl). A partly covered pixel must be blended over what lies
// behind it, so what is behind is drawn first:
//
//   0. the blurred shadows into the shadow map (a 32x32 texture on the ground plane),
//      computed on the CPU;
//   1. the background, by glClear (a full-screen pass would cost llvmpipe far more);
//   2. the ground's grid, and its shadows over it, drawn only over the shadows' box (when
//      the eye is below the ground, the ground is in front of the figures: after them);
//   3. solid figures, once: each covered pixel blended over what is there, writing depth,
//      the capsules back to front (by their centres' depth);
//   4. ghosts: their front-most surface once (depth, then colour where equal), their edges
//      once per pixel (the stencil);
//   5. 2-D lines.
//
// llvmpipe runs the whole fragment shader for every pixel of every capsule's rectangle
// (it runs both sides of each branch), so each pass over the figures costs the same: one
// pass replaces two, the fully covered pixels, then the ground, then the partly covered ones
// (bench/RESULTS.md, "Capsules in one pass, back to front"). Where two
// capsules' order by centre is not their order at a pixel (a crossing, a bone entering
// its joint's sphere), the partly covered pixel of the one in front, drawn first, hides the
// other: up to about 90 pixels a frame of the walk change by more than 3 levels, each at a
// silhouette, none visible as a fringe at 640x480.
//
// The picture is drawn upside down (the projection flips y), so that glReadPixels, which
// starts at y = 0, gives the rows top first with no copy.

namespace kinema::render {
namespace {

// Per capsule: start.xyz, radius, end.xyz, colour rgba (linear, alpha = opacity).
constexpr int floats_per_capsule = 11;
// Shadows (shaders/floor_shadow.frag.glsl's limits): casters, tiles per side of their box, and
// entries in the tiles' lists of casters; the shadow map's size. 16 tiles a side rather
// than 8: the exact casters (a walk's feet and shins) share fewer tiles, which is faster;
// 32 gained nothing (bench/RESULTS.md, "Shadows: tiles and a shadow map on the CPU").
constexpr int max_casters = 128, max_tiles_per_side = 16, max_tile_entries = 1024;
constexpr int shadow_map_size = 32;
// A caster goes into the shadow map when its shadow's edge (the smoothstep from r - blur/2
// to r + blur) is at least this many texels wide everywhere: bilinear interpolation of a
// smoothstep over 6 texels is off by under 2.1% of its strength (these are at least 0.23
// figure heights up, so at most 0.24 dark: 0.5% of full scale). The same casters went
// into a 64x64 map over 12 texels: this one costs a quarter of its computing, 0.3 ms a
// 640x480 frame, and the walk's frames differ from that map's by at most 2 levels, in
// some 2,700 pixels of the shadows (bench/RESULTS.md, "Issue 27's targets"). Every caster
// computed exactly, or drawn as one quad at full resolution, cost far more (bench/RESULTS.md,
// "Shadows: tiles and a shadow map on the CPU").
constexpr double shadow_map_edge_texels = 6.0;
// A caster's shadow is left out of a tile where it is fainter than this (alpha): less than
// a quarter of an 8-bit step of the final colour.
constexpr double shadow_epsilon = 1.0 / 512;
// The shadows' colour, a cool near-black (linear).
constexpr float shadow_color[3] = {0.02f, 0.02f, 0.03f};

Eigen::Vector3f linear(const Color& c) {
  return {float(srgb_to_linear(c.r)), float(srgb_to_linear(c.g)), float(srgb_to_linear(c.b))};
}

struct View {
  Eigen::Matrix4f view_projection;
  Eigen::Vector3f eye, right, up, back;  // camera frame in world space
  // Device x, y per unit of view-space x / -z and y / -z (orthographic: of x and y): the
  // projection's scale, its flip included.
  Eigen::Vector2f device_scale;
  Eigen::Vector3f ray_x, ray_y;  // view ray change per unit of device x and y
  bool orthographic;
  Eigen::Vector3f origin_x, origin_y;  // orthographic: the ray's start per unit of x and y
};

View make_view(const Camera& camera, int width, int height) {
  const double aspect = double(width) / height;
  const Eigen::Vector3d forward = (camera.target - camera.eye).normalized();
  const Eigen::Vector3d right = forward.cross(camera.screen_up.value_or(camera.up)).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = right.transpose();
  view.block<1, 3>(1, 0) = up.transpose();
  view.block<1, 3>(2, 0) = -forward.transpose();
  view.block<3, 1>(0, 3) = -view.block<3, 3>(0, 0) * camera.eye;

  const double n = camera.near_distance, far = camera.far_distance;
  Eigen::Matrix4d projection = Eigen::Matrix4d::Zero();
  if (camera.ortho_height > 0) {
    // Parallel rays: each pixel's starts on the plane through the eye, all along forward.
    const double half = 0.5 * camera.ortho_height;
    projection(0, 0) = 1.0 / (half * aspect);
    projection(1, 1) = -1.0 / half;  // upside down: the top row at y = 0
    projection(2, 2) = 2.0 / (n - far);
    projection(2, 3) = (far + n) / (n - far);
    projection(3, 3) = 1.0;
    return {(projection * view).cast<float>(),
            camera.eye.cast<float>(),
            right.cast<float>(),
            up.cast<float>(),
            (-forward).cast<float>(),
            Eigen::Vector2f(float(projection(0, 0)), float(projection(1, 1))),
            Eigen::Vector3f::Zero(),
            Eigen::Vector3f::Zero(),
            true,
            (right * half * aspect).cast<float>(),
            (-up * half).cast<float>()};
  }
  const double tan_half = std::tan(camera.fov_y_deg * std::numbers::pi / 360.0);
  projection(0, 0) = 1.0 / (tan_half * aspect);
  projection(1, 1) = -1.0 / tan_half;  // upside down: the top row at y = 0
  projection(2, 2) = (far + n) / (n - far);
  projection(2, 3) = 2.0 * far * n / (n - far);
  projection(3, 2) = -1.0;
  return {(projection * view).cast<float>(),
          camera.eye.cast<float>(),
          right.cast<float>(),
          up.cast<float>(),
          (-forward).cast<float>(),
          Eigen::Vector2f(float(projection(0, 0)), float(projection(1, 1))),
          (right * tan_half * aspect).cast<float>(),
          (-up * tan_half).cast<float>(),
          false,
          Eigen::Vector3f::Zero(),
          Eigen::Vector3f::Zero()};
}

// The in-plane axes of the ground: u is the coordinate axis least aligned with `up`
// (so grid lines run along world axes), v = up × u, so that u × v = up.
void ground_axes(const Eigen::Vector3d& up, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  int least = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(up[i]) < std::abs(up[least])) least = i;
  }
  // Prefer the axis after the up axis (Y-up: Z) when two are equally unaligned.
  int up_axis = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(up[i]) > std::abs(up[up_axis])) up_axis = i;
  }
  const int next = (up_axis + 1) % 3;
  if (std::abs(up[next]) <= std::abs(up[least]) + 1e-12) least = next;
  Eigen::Vector3d axis = Eigen::Vector3d::Unit(least);
  u = (axis - up * up.dot(axis)).normalized();
  v = up.cross(u);
}

// A buffer rewritten every frame: grown (glBufferData) only when a frame needs more than
// it holds, otherwise overwritten in place (glBufferSubData).
struct StreamBuffer {
  GLuint id = 0;
  std::size_t capacity = 0;  // bytes

  void upload(const std::vector<float>& data) {
    const std::size_t bytes = data.size() * sizeof(float);
    gl::BindBuffer(GL_ARRAY_BUFFER, id);
    if (bytes > capacity) {
      capacity = std::max(bytes, 2 * capacity);
      gl::BufferData(GL_ARRAY_BUFFER, GLsizeiptr(capacity), nullptr, GL_DYNAMIC_DRAW);
    }
    if (bytes > 0) gl::BufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(bytes), data.data());
  }
};

// A vertex array reading `floats` per vertex from `buffer`: attribute i of `sizes`,
// divisor `divisor` (1: per instance), from `first_float` on.
void point_attributes(GLuint buffer, std::initializer_list<int> sizes, GLuint first_location,
                      GLuint divisor, std::size_t first_float = 0) {
  int stride = 0;
  for (int size : sizes) stride += size;
  gl::BindBuffer(GL_ARRAY_BUFFER, buffer);
  std::size_t offset = first_float;
  GLuint location = first_location;
  for (int size : sizes) {
    gl::EnableVertexAttribArray(location);
    gl::VertexAttribPointer(location, size, GL_FLOAT, GL_FALSE, GLsizei(stride * sizeof(float)),
                            reinterpret_cast<const void*>(offset * sizeof(float)));
    gl::VertexAttribDivisor(location, divisor);
    offset += std::size_t(size);
    ++location;
  }
}

// The ground plane of a scene, in the terms the shaders use.
struct Plane {
  Eigen::Vector3d up, axis_u, axis_v;
  double height;           // along up
  Eigen::Vector2d centre;  // the fade's centre, plane u, v
};

Plane make_plane(const Ground& ground) {
  Plane plane;
  plane.up = ground.up.normalized();
  ground_axes(plane.up, plane.axis_u, plane.axis_v);
  plane.height = plane.up.dot(ground.centre);
  plane.centre = {plane.axis_u.dot(ground.centre), plane.axis_v.dot(ground.centre)};
  return plane;
}

void uniform3(GLint location, const Eigen::Vector3d& value) {
  gl::Uniform3f(location, float(value.x()), float(value.y()), float(value.z()));
}
void uniform3(GLint location, const Eigen::Vector3f& value) {
  gl::Uniform3f(location, value.x(), value.y(), value.z());
}

// A row of the shadow map's texels, or part of one (no heap: at most the map's width).
using TexelRow = Eigen::Array<float, Eigen::Dynamic, 1, Eigen::ColMajor, shadow_map_size, 1>;

// Inverse of smoothstep(0, 1, x) = 3x² - 2x³ on 0..1.
double inverse_smoothstep(double y) { return 0.5 - std::sin(std::asin(1.0 - 2.0 * y) / 3.0); }

}  // namespace

struct Renderer::Impl {
  // First: everything below needs it current.
  std::unique_ptr<GlContext> context;
  ShaderProgram figure_program{"figure.vert.glsl", "figure.frag.glsl"};
  ShaderProgram ground_program{"ground.vert.glsl", "ground.frag.glsl"};
  ShaderProgram floor_shadow_program{"floor_shadow.vert.glsl", "floor_shadow.frag.glsl"};
  ShaderProgram floor_map_program{"floor_shadow.vert.glsl", "floor_shadow_map.frag.glsl"};
  ShaderProgram overlay_program{"overlay.vert.glsl", "overlay.frag.glsl"};
  Framebuffers framebuffers;

  // Uniform locations, looked up once.
  struct {
    GLint view_projection, view_rotation, device_scale, eye, half_size, ray_centre, ray_x, ray_y,
        up, light_direction, covered, orthographic, origin_x, origin_y;
  } figure_uniforms;
  // Both ground programs place their polygon on the plane with these.
  struct PlaneUniforms {
    GLint view_projection, origin, axis_u, axis_v;
  };
  struct {
    PlaneUniforms plane;
    GLint centre, fade_radius, grid_spacing, line_color;
  } ground_uniforms;
  struct {
    PlaneUniforms plane;
    GLint strength, color, falloff, caster_start, caster_end, tiles, shadow_box, tile_lists,
        tile_casters, map_box, shadow_map;
  } floor_shadow_uniforms;
  struct {
    PlaneUniforms plane;
    GLint strength, color, map_box, shadow_map;
  } floor_map_uniforms;
  struct {
    GLint size, color;
  } overlay_uniforms;

  static constexpr int ground_sides = 16;  // of the polygon around the grid's disc

  GLuint quad_vao = 0, quad_vertices = 0;  // capsules: a rectangle per instance
  GLuint ground_vao = 0, ground_vertices = 0;
  GLuint box_vao = 0;  // the floor shadows' rectangles: shadow_rectangles
  GLuint overlay_vao = 0;
  GLuint shadow_map = 0;
  StreamBuffer capsules, overlay, shadow_rectangles;

  // Reused between frames.
  std::vector<float> capsule_data, line_data, rectangle_data;
  std::vector<float> caster_start, caster_end;  // 4 floats per caster, as the shader's
  std::vector<float> map_caster_data;           // start and end, for the shadow map
  // The shadow map, before it is 8-bit and as it is uploaded.
  Eigen::Array<float, shadow_map_size * shadow_map_size, 1> shadow_texels;
  std::array<std::uint8_t, shadow_map_size * shadow_map_size> shadow_bytes;
  std::vector<std::pair<float, std::size_t>> map_order;  // darkest, first of its floats
  std::vector<Eigen::AlignedBox2d> caster_reach;         // where each caster's shadow can show
  std::vector<int> tile_lists, tile_casters;             // as the shader's u_tile_*
  // This frame's shadow rectangles in rectangle_data: first the sharp casters' box's
  // vertices (floor_shadow_program), then those around it (floor_map_program).
  GLsizei sharp_vertices = 0, map_vertices = 0;
  struct Range {
    GLsizei first, count;
  };
  std::vector<Range> ghosts;
  // The solid capsules, sorted back to front: depth along the view's back vector (the
  // farthest least), then their order in the scene, so that equal depths keep it.
  struct Sorted {
    float depth;
    int order;
    const Capsule* capsule;
    bool operator<(const Sorted& other) const {
      return depth < other.depth || (depth == other.depth && order < other.order);
    }
  };
  std::vector<Sorted> back_to_front;
  std::vector<std::uint8_t> coverage;  // a transparent frame's second drawing

  explicit Impl(GlBackend backend) : context(GlContext::create(backend)) {
    gl::Enable(GL_FRAMEBUFFER_SRGB);
    find_uniforms();
    GLuint buffers[5];
    gl::GenBuffers(5, buffers);
    quad_vertices = buffers[0];
    ground_vertices = buffers[1];
    capsules.id = buffers[2];
    overlay.id = buffers[3];
    shadow_rectangles.id = buffers[4];
    GLuint arrays[4];
    gl::GenVertexArrays(4, arrays);
    quad_vao = arrays[0];
    ground_vao = arrays[1];
    overlay_vao = arrays[2];
    box_vao = arrays[3];

    const float quad[] = {-1, -1, 1, -1, -1, 1, 1, 1};  // a triangle strip
    gl::BindVertexArray(quad_vao);
    gl::BindBuffer(GL_ARRAY_BUFFER, quad_vertices);
    gl::BufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
    point_attributes(quad_vertices, {2}, 0, 0);
    point_capsules(0);
    gl::BindVertexArray(box_vao);
    point_attributes(shadow_rectangles.id, {2}, 0, 0);
    make_shadow_map();

    // A polygon around the unit circle (a triangle fan), its sides tangent to the circle.
    float polygon[2 * ground_sides];
    const double corner = 1.0 / std::cos(std::numbers::pi / ground_sides);
    for (int i = 0; i < ground_sides; ++i) {
      const double angle = 2.0 * std::numbers::pi * i / ground_sides;
      polygon[2 * i] = float(corner * std::cos(angle));
      polygon[2 * i + 1] = float(corner * std::sin(angle));
    }
    gl::BindVertexArray(ground_vao);
    gl::BindBuffer(GL_ARRAY_BUFFER, ground_vertices);
    gl::BufferData(GL_ARRAY_BUFFER, sizeof polygon, polygon, GL_STATIC_DRAW);
    point_attributes(ground_vertices, {2}, 0, 0);

    gl::BindVertexArray(overlay_vao);
    point_attributes(overlay.id, {2}, 0, 0);
    gl::BindVertexArray(0);
    gl::check("creating meshes");
  }

  ~Impl() {
    // Another renderer's context may be current on this thread: these names are ours.
    try {
      context->make_current();
    } catch (const std::runtime_error&) {
      return;  // the context is gone or lost: so are its objects
    }
    const GLuint buffers[] = {quad_vertices, ground_vertices, capsules.id, overlay.id,
                              shadow_rectangles.id};
    gl::DeleteBuffers(5, buffers);
    const GLuint arrays[] = {quad_vao, ground_vao, overlay_vao, box_vao};
    gl::DeleteVertexArrays(4, arrays);
    gl::DeleteTextures(1, &shadow_map);
  }

  void make_shadow_map() {
    gl::GenTextures(1, &shadow_map);
    gl::BindTexture(GL_TEXTURE_2D, shadow_map);
    gl::TexImage2D(GL_TEXTURE_2D, 0, GL_R8, shadow_map_size, shadow_map_size, 0, GL_RED,
                   GL_UNSIGNED_BYTE, nullptr);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    // Texture unit 0, bound for good: fill_shadow_map's uploads and the floor shadows'
    // shaders find it there.
    floor_shadow_program.use();
    gl::Uniform1i(floor_shadow_uniforms.shadow_map, 0);
    floor_map_program.use();
    gl::Uniform1i(floor_map_uniforms.shadow_map, 0);
  }

  void find_uniforms() {
    const auto f = [&](const char* name) { return figure_program.uniform(name); };
    figure_uniforms = {f("u_view_projection"),
                       f("u_view_rotation"),
                       f("u_device_scale"),
                       f("u_eye"),
                       f("u_half_size"),
                       f("u_ray_centre"),
                       f("u_ray_x"),
                       f("u_ray_y"),
                       f("u_up"),
                       f("u_light_direction"),
                       f("u_covered"),
                       f("u_orthographic"),
                       f("u_origin_x"),
                       f("u_origin_y")};
    const auto plane = [](const ShaderProgram& program) {
      return PlaneUniforms{program.uniform("u_view_projection"), program.uniform("u_origin"),
                           program.uniform("u_axis_u"), program.uniform("u_axis_v")};
    };
    const auto g = [&](const char* name) { return ground_program.uniform(name); };
    ground_uniforms = {plane(ground_program), g("u_centre"), g("u_fade_radius"),
                       g("u_grid_spacing"), g("u_line_color")};
    const auto s = [&](const char* name) { return floor_shadow_program.uniform(name); };
    floor_shadow_uniforms = {plane(floor_shadow_program),
                             s("u_shadow_strength"),
                             s("u_shadow_color"),
                             s("u_shadow_falloff"),
                             s("u_caster_start"),
                             s("u_caster_end"),
                             s("u_tiles"),
                             s("u_shadow_box"),
                             s("u_tile_lists"),
                             s("u_tile_casters"),
                             s("u_map_box"),
                             s("u_shadow_map")};
    const auto m = [&](const char* name) { return floor_map_program.uniform(name); };
    floor_map_uniforms = {plane(floor_map_program), m("u_shadow_strength"), m("u_shadow_color"),
                          m("u_map_box"), m("u_shadow_map")};
    overlay_uniforms = {overlay_program.uniform("u_size"), overlay_program.uniform("u_color")};
  }

  // Points the rectangle's per-instance attributes at capsule `first` of the capsule buffer
  // (OpenGL 3.3 has no base instance for instanced draws).
  void point_capsules(GLsizei first) {
    gl::BindVertexArray(quad_vao);
    point_attributes(capsules.id, {4, 3, 4}, 1, 1, std::size_t(first) * floats_per_capsule);
  }

  void append_capsule(const Capsule& capsule, float opacity) {
    const Eigen::Vector3f color = linear(capsule.color);
    capsule_data.insert(
        capsule_data.end(),
        {capsule.start.x(), capsule.start.y(), capsule.start.z(), capsule.radius, capsule.end.x(),
         capsule.end.y(), capsule.end.z(), color.x(), color.y(), color.z(), opacity});
  }

  void append_capsules(const Figure& figure) {
    const float opacity = std::min(figure.opacity, 1.0f);
    for (const Capsule& capsule : figure.capsules) append_capsule(capsule, opacity);
  }

  // Uploads every capsule, the solid figures' first (drawn together, back to front), then
  // each ghost's; returns how many are solid.
  GLsizei upload_capsules(const Scene& scene, const View& view) {
    capsule_data.clear();
    ghosts.clear();
    back_to_front.clear();
    for (const Figure& figure : scene.figures) {
      if (figure.opacity < 1.0f) continue;
      for (const Capsule& capsule : figure.capsules) {
        const float depth = (0.5f * (capsule.start + capsule.end) - view.eye).dot(view.back);
        back_to_front.push_back({depth, int(back_to_front.size()), &capsule});
      }
    }
    // std::sort with the order as the tie-break: stable_sort's buffer would be a per-frame
    // allocation.
    std::sort(back_to_front.begin(), back_to_front.end());
    for (const Sorted& sorted : back_to_front) append_capsule(*sorted.capsule, 1.0f);
    const GLsizei solid = GLsizei(back_to_front.size());
    for (const Figure& figure : scene.figures) {
      if (figure.opacity >= 1.0f || figure.opacity <= 0.0f || figure.capsules.empty()) continue;
      ghosts.push_back(
          {GLsizei(capsule_data.size() / floats_per_capsule), GLsizei(figure.capsules.size())});
      append_capsules(figure);
    }
    capsules.upload(capsule_data);
    return solid;
  }

  // Uniforms keep their values in the program, so this is done once per frame.
  void set_figure_uniforms(const Scene& scene, const View& view, const Eigen::Vector3f& world_up) {
    figure_program.use();
    const auto& u = figure_uniforms;
    gl::UniformMatrix4fv(u.view_projection, 1, GL_FALSE, view.view_projection.data());
    uniform3(u.eye, view.eye);
    gl::Uniform2f(u.half_size, 0.5f * float(scene.width), 0.5f * float(scene.height));
    Eigen::Matrix3f rotation;
    rotation << view.right.transpose(), view.up.transpose(), view.back.transpose();
    gl::UniformMatrix3fv(u.view_rotation, 1, GL_FALSE, rotation.data());
    gl::Uniform2f(u.device_scale, view.device_scale.x(), view.device_scale.y());
    uniform3(u.ray_centre, Eigen::Vector3f(-view.back));
    uniform3(u.ray_x, view.ray_x);
    uniform3(u.ray_y, view.ray_y);
    gl::Uniform1i(u.orthographic, view.orthographic);
    uniform3(u.origin_x, view.origin_x);
    uniform3(u.origin_y, view.origin_y);
    uniform3(u.up, world_up);
    // The key light moves with the camera (above, to the left, in front), so the figure is
    // lit the same from every azimuth.
    const Eigen::Vector3f light =
        (-0.45f * view.right + 0.85f * world_up + 0.55f * view.back).normalized();
    uniform3(u.light_direction, light);
  }

  // Which of their pixels draw_capsules draws (shaders/figure.frag.glsl's u_covered).
  enum class Covered { fully = 0, partly = 1, at_all = 2 };

  void draw_capsules(Range range, Covered covered) {
    gl::Uniform1i(figure_uniforms.covered, int(covered));
    gl::DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, range.count);
  }

  void draw_ghost(std::size_t index) {
    const Range range = ghosts[index];
    point_capsules(range.first);
    // Depth first, then colour where it is the front-most surface, so that its own
    // overlapping capsules do not stack up into darker patches; its edges where no part of
    // it has coloured the pixel yet (the stencil holds the ghost's number there).
    const GLint mark = GLint(index % 255) + 1;
    gl::DepthMask(GL_TRUE);
    gl::ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    draw_capsules(range, Covered::fully);
    gl::ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    gl::DepthMask(GL_FALSE);
    gl::Enable(GL_STENCIL_TEST);
    gl::StencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    gl::StencilFunc(GL_ALWAYS, mark, 0xff);
    gl::DepthFunc(GL_LEQUAL);
    draw_capsules(range, Covered::fully);
    gl::DepthFunc(GL_LESS);
    gl::StencilFunc(GL_NOTEQUAL, mark, 0xff);
    draw_capsules(range, Covered::partly);
    gl::Disable(GL_STENCIL_TEST);
  }

  static void set_plane(const PlaneUniforms& u, const Plane& plane, const View& view) {
    gl::UniformMatrix4fv(u.view_projection, 1, GL_FALSE, view.view_projection.data());
    uniform3(u.origin, Eigen::Vector3d(plane.up * plane.height));
    uniform3(u.axis_u, plane.axis_u);
    uniform3(u.axis_v, plane.axis_v);
  }

  // The grid, then the shadows over it (premultiplied "over" twice is the shadow over the
  // grid over the background). Drawn after the figures (the eye below the ground), tested
  // against their depth, but never hiding them: it writes none.
  void draw_ground(const Ground& ground, const Plane& plane, const View& view) {
    ground_program.use();
    const auto& u = ground_uniforms;
    set_plane(u.plane, plane, view);
    gl::Uniform2f(u.centre, float(plane.centre.x()), float(plane.centre.y()));
    gl::Uniform1f(u.fade_radius, float(ground.fade_radius));
    gl::Uniform1f(u.grid_spacing, float(ground.grid_spacing));
    uniform3(u.line_color, linear(ground.line_color));
    gl::BindVertexArray(ground_vao);
    gl::DrawArrays(GL_TRIANGLE_FAN, 0, ground_sides);
    if (sharp_vertices + map_vertices == 0) return;
    gl::BindVertexArray(box_vao);
    if (sharp_vertices > 0) {
      floor_shadow_program.use();
      set_plane(floor_shadow_uniforms.plane, plane, view);
      gl::Uniform1f(floor_shadow_uniforms.strength, ground.shadow_strength);
      gl::Uniform3fv(floor_shadow_uniforms.color, 1, shadow_color);
      gl::DrawArrays(GL_TRIANGLES, 0, sharp_vertices);
    }
    if (map_vertices > 0) {
      floor_map_program.use();
      set_plane(floor_map_uniforms.plane, plane, view);
      gl::Uniform1f(floor_map_uniforms.strength, ground.shadow_strength);
      gl::Uniform3fv(floor_map_uniforms.color, 1, shadow_color);
      gl::DrawArrays(GL_TRIANGLES, sharp_vertices, map_vertices);
    }
  }

  // Shadow casters: every capsule of every figure that casts one, fainter for ghosts, leaving out
  // those too high above the floor to leave a visible mark. The blurred ones are computed into the
  // shadow map; the sharp ones are listed per tile for the floor shadows' shader.
  void prepare_shadows(const Scene& scene, const Plane& plane) {
    // A body a quarter of the figure's height above the floor casts a shadow e times fainter
    // than one touching it.
    const double falloff = std::max(0.25 * tallest_above(scene, plane), 1e-6);
    const Eigen::AlignedBox2d box = list_casters(scene, plane, falloff);
    floor_shadow_program.use();
    gl::Uniform1f(floor_shadow_uniforms.falloff, float(falloff));
    sharp_vertices = map_vertices = 0;
    if (caster_reach.empty()) return;
    keep_sharp_casters(box.sizes().maxCoeff() / shadow_map_size);
    fill_shadow_map(box, float(falloff));  // zeros when none is blurred: the sharp ones sample it
    const bool blurred = !map_caster_data.empty();
    Eigen::AlignedBox2d sharp_box;
    for (const Eigen::AlignedBox2d& reach : caster_reach) sharp_box.extend(reach);
    if (!sharp_box.isEmpty()) upload_sharp_casters(sharp_box, tile_sharp_casters(sharp_box));
    const Eigen::Vector4f map_box(float(box.min().x()), float(box.min().y()),
                                  float(1.0 / box.sizes().x()), float(1.0 / box.sizes().y()));
    gl::Uniform4fv(floor_shadow_uniforms.map_box, 1, map_box.data());
    floor_map_program.use();
    gl::Uniform4fv(floor_map_uniforms.map_box, 1, map_box.data());
    make_shadow_rectangles(box, sharp_box, blurred);
  }

  // The rectangles the floor shadows are drawn over: the sharp casters' box, and the rest
  // of the shadows' box around it (up to 8 rectangles, when there are blurred casters), cut
  // along the lines through the sharp box's sides so that neighbours share their corners
  // (no pixel drawn twice or missed along a seam).
  void make_shadow_rectangles(const Eigen::AlignedBox2d& box, const Eigen::AlignedBox2d& sharp,
                              bool blurred) {
    rectangle_data.clear();
    const auto add = [&](double u0, double v0, double u1, double v1) {
      if (u1 <= u0 || v1 <= v0) return;
      const float u[2] = {float(u0), float(u1)}, v[2] = {float(v0), float(v1)};
      for (int k : {0, 1, 2, 2, 1, 3})
        rectangle_data.insert(rectangle_data.end(), {u[k & 1], v[k >> 1]});
    };
    if (!sharp.isEmpty()) add(sharp.min().x(), sharp.min().y(), sharp.max().x(), sharp.max().y());
    sharp_vertices = GLsizei(rectangle_data.size() / 2);
    if (blurred && sharp.isEmpty()) {
      add(box.min().x(), box.min().y(), box.max().x(), box.max().y());
    } else if (blurred) {
      const double us[4] = {box.min().x(), sharp.min().x(), sharp.max().x(), box.max().x()};
      const double vs[4] = {box.min().y(), sharp.min().y(), sharp.max().y(), box.max().y()};
      for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 3; ++i) {
          if (i != 1 || j != 1) add(us[i], vs[j], us[i + 1], vs[j + 1]);
        }
      }
    }
    map_vertices = GLsizei(rectangle_data.size() / 2) - sharp_vertices;
    shadow_rectangles.upload(rectangle_data);
  }

  // How far the highest capsule end of the scene is above the plane.
  static double tallest_above(const Scene& scene, const Plane& plane) {
    const Eigen::Vector3d& up = plane.up;
    double tallest = 0.0;
    for (const Figure& figure : scene.figures) {
      if (!figure.casts_shadow) continue;
      for (const Capsule& capsule : figure.capsules) {
        tallest = std::max({tallest, up.dot(capsule.start.cast<double>()) - plane.height,
                            up.dot(capsule.end.cast<double>()) - plane.height});
      }
    }
    return tallest;
  }

  // Every caster into caster_start, caster_end and caster_reach (its footprint on the plane
  // as far as its shadow reaches); returns the box of all footprints.
  Eigen::AlignedBox2d list_casters(const Scene& scene, const Plane& plane, double falloff) {
    const Eigen::Vector3d& up = plane.up;
    const double strength = scene.ground->shadow_strength;
    caster_start.clear();  // every caster, for now
    caster_end.clear();
    caster_reach.clear();
    Eigen::AlignedBox2d box;
    for (const Figure& figure : scene.figures) {
      if (!figure.casts_shadow) continue;
      for (const Capsule& capsule : figure.capsules) {
        if (int(caster_reach.size()) >= max_casters) break;
        const Eigen::Vector3d s = capsule.start.cast<double>(), e = capsule.end.cast<double>();
        const double hs = std::max(0.0, up.dot(s) - plane.height - capsule.radius);
        const double he = std::max(0.0, up.dot(e) - plane.height - capsule.radius);
        const double darkest = std::exp(-std::min(hs, he) / falloff) * figure.opacity;
        if (darkest < 0.01 || darkest * strength <= shadow_epsilon) continue;
        // The shadow is 1 - smoothstep(r - blur / 2, r + blur, d), times at most `darkest`
        // x strength; it stays under shadow_epsilon beyond `reach`.
        const double blur = 0.6 * capsule.radius + 0.45 * std::max(hs, he);
        const double x = inverse_smoothstep(1.0 - shadow_epsilon / (darkest * strength));
        const double reach = capsule.radius + std::max(1.5 * x - 0.5, 0.0) * blur;
        const Eigen::Vector2d a(plane.axis_u.dot(s), plane.axis_v.dot(s));
        const Eigen::Vector2d b(plane.axis_u.dot(e), plane.axis_v.dot(e));
        Eigen::AlignedBox2d footprint(a.cwiseMin(b), a.cwiseMax(b));
        footprint.min().array() -= reach;
        footprint.max().array() += reach;
        caster_reach.push_back(footprint);
        box.extend(footprint);
        caster_start.insert(caster_start.end(),
                            {float(a.x()), float(a.y()), float(hs), capsule.radius});
        caster_end.insert(caster_end.end(),
                          {float(b.x()), float(b.y()), float(he), std::min(figure.opacity, 1.0f)});
      }
    }
    return box;
  }

  // Blurred casters to map_caster_data (for the map of `texel` units a texel), the others
  // kept, in order, for the exact lists.
  void keep_sharp_casters(double texel) {
    map_caster_data.clear();
    std::size_t kept = 0;
    for (std::size_t i = 0; i < caster_reach.size(); ++i) {
      const float* start = &caster_start[4 * i];
      const float* end = &caster_end[4 * i];
      const double sharpest_edge = 1.5 * (0.6 * start[3] + 0.45 * std::min(start[2], end[2]));
      if (sharpest_edge >= shadow_map_edge_texels * texel) {
        map_caster_data.insert(map_caster_data.end(), start, start + 4);
        map_caster_data.insert(map_caster_data.end(), end, end + 4);
      } else {
        std::copy(start, start + 4, &caster_start[4 * kept]);
        std::copy(end, end + 4, &caster_end[4 * kept]);
        caster_reach[kept++] = caster_reach[i];
      }
    }
    caster_reach.resize(kept);
  }

  // The sharp casters listed per tile of `box` into tile_lists and tile_casters, in the
  // finest tiling whose lists fit; returns the tiles per side.
  int tile_sharp_casters(const Eigen::AlignedBox2d& box) {
    const Eigen::Vector2d size = box.sizes();
    const int casters = int(caster_reach.size());
    int tiles = max_tiles_per_side;
    const auto tile_box = [&](int tiles, int tx, int ty) {
      const Eigen::Vector2d step = size / tiles;
      const Eigen::Vector2d corner = box.min() + Eigen::Vector2d(tx * step.x(), ty * step.y());
      return Eigen::AlignedBox2d(corner, corner + step);
    };
    for (;; tiles /= 2) {
      tile_lists.clear();
      tile_casters.clear();
      for (int ty = 0; ty < tiles; ++ty) {
        for (int tx = 0; tx < tiles; ++tx) {
          const Eigen::AlignedBox2d tile = tile_box(tiles, tx, ty);
          tile_lists.push_back(int(tile_casters.size()));
          for (int i = 0; i < casters; ++i) {
            if (caster_reach[std::size_t(i)].intersects(tile)) tile_casters.push_back(i);
          }
          tile_lists.push_back(int(tile_casters.size()) - tile_lists.back());
        }
      }
      if (int(tile_casters.size()) <= max_tile_entries || tiles == 1) break;
    }
    tile_casters.resize((tile_casters.size() + 3) / 4 * 4, 0);
    return tiles;
  }

  // The sharp casters and their tile lists to the floor shadows' uniforms.
  void upload_sharp_casters(const Eigen::AlignedBox2d& box, int tiles) {
    const auto& u = floor_shadow_uniforms;
    const Eigen::Vector2d size = box.sizes();
    const int casters = int(caster_reach.size());
    if (casters > 0) {
      gl::Uniform4fv(u.caster_start, casters, caster_start.data());
      gl::Uniform4fv(u.caster_end, casters, caster_end.data());
    }
    gl::Uniform1i(u.tiles, tiles);
    gl::Uniform4f(u.shadow_box, float(box.min().x()), float(box.min().y()), float(tiles / size.x()),
                  float(tiles / size.y()));
    gl::Uniform2iv(u.tile_lists, tiles * tiles, tile_lists.data());
    if (!tile_casters.empty()) {
      gl::Uniform4iv(u.tile_casters, GLsizei(tile_casters.size() / 4), tile_casters.data());
    }
  }

  // The strongest of the blurred casters' shadows over `box`, into the shadow map: at each
  // texel's centre, the maximum over the casters of shaders/floor_shadow.frag.glsl's
  // shadow, rounded to 8 bits as a GL_MAX blend into the texture would. Computed here
  // rather than drawn: drawn, the map was a scene of its own before the frame's, one 64x64
  // tile that one rasteriser thread drew while the others waited. Here, vectorised, it costs
  // about the CPU llvmpipe took, and the frame is one scene, which is faster end to end
  // (bench/RESULTS.md, "Shadows: tiles and a shadow map on the CPU"). Every 20th frame of
  // the walk came out the same but for 2 pixels, by 1 level.
  void fill_shadow_map(const Eigen::AlignedBox2d& box, float falloff) {
    constexpr int n = shadow_map_size;
    shadow_texels.setZero();
    const Eigen::Vector2f corner = box.min().cast<float>();
    const Eigen::Vector2f texel = (box.sizes() / n).cast<float>();
    Eigen::Array<float, n, 1> centres_x;
    for (int i = 0; i < n; ++i) centres_x[i] = corner.x() + (i + 0.5f) * texel.x();
    // Strongest first, so that the weaker ones find more of the map dark enough already.
    const float rate = -1.0f / falloff;
    map_order.clear();
    for (std::size_t c = 0; c < map_caster_data.size(); c += 8) {
      const float* start = &map_caster_data[c];
      map_order.push_back(
          {std::exp(rate * std::min(start[2], start[6])) * start[7], c});  // heights >= 0
    }
    std::sort(map_order.begin(), map_order.end(), std::greater<>());
    for (const auto& [darkest, c] : map_order) {
      const float* start = &map_caster_data[c];
      const float* end = start + 4;
      const Eigen::Vector2f a(start[0], start[1]), b(end[0], end[1]);
      const Eigen::Vector2f ab = b - a;
      const float length2 = std::max(ab.dot(ab), 1e-12f);
      const float radius = start[3], opacity = end[3];
      // Beyond radius + blur the shadow is 0: the texels within that of the segment.
      const float reach = 1.6f * radius + 0.45f * std::max(start[2], end[2]);
      const auto first = [&](float lo, int axis) {
        return std::clamp(int(std::ceil((lo - corner[axis]) / texel[axis] - 0.5f)), 0, n);
      };
      const auto last = [&](float hi, int axis) {
        return std::clamp(int(std::floor((hi - corner[axis]) / texel[axis] - 0.5f)) + 1, 0, n);
      };
      const Eigen::Vector2f lo = a.cwiseMin(b).array() - reach;
      const Eigen::Vector2f hi = a.cwiseMax(b).array() + reach;
      const int x0 = first(lo.x(), 0), x1 = last(hi.x(), 0);
      const int y0 = first(lo.y(), 1), y1 = last(hi.y(), 1);
      if (x0 >= x1) continue;
      // A row of texels at a time, as Eigen arrays (vectorised, exp included). Beyond
      // radius + blur, u is 1 and the shadow exactly 0.
      const auto x = centres_x.segment(x0, x1 - x0);
      const float inverse_length2 = 1.0f / length2;
      for (int y = y0; y < y1; ++y) {
        auto row = shadow_texels.segment(y * n + x0, x1 - x0);
        if (row.minCoeff() >= darkest) continue;  // as dark as this caster gets anywhere
        const TexelRow dx = x - a.x();
        const float dy = corner.y() + (y + 0.5f) * texel.y() - a.y();
        const TexelRow t = ((dx * ab.x() + dy * ab.y()) * inverse_length2).max(0.0f).min(1.0f);
        const TexelRow height = (start[2] + (end[2] - start[2]) * t).max(0.0f);
        const TexelRow blur = 0.6f * radius + 0.45f * height;
        const TexelRow d = ((dx - t * ab.x()).square() + (dy - t * ab.y()).square()).sqrt();
        // smoothstep(radius - blur / 2, radius + blur, d)
        const TexelRow u = ((d - radius + 0.5f * blur) / (1.5f * blur)).max(0.0f).min(1.0f);
        row = row.max((1.0f - u.square() * (3.0f - 2.0f * u)) * (rate * height).exp() * opacity);
      }
    }
    for (int i = 0; i < n * n; ++i)
      shadow_bytes[std::size_t(i)] =
          std::uint8_t(std::clamp(shadow_texels[i], 0.0f, 1.0f) * 255.0f + 0.5f);
    gl::TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, n, n, GL_RED, GL_UNSIGNED_BYTE, shadow_bytes.data());
  }

  void draw_lines(const Scene& scene) {
    overlay_program.use();
    gl::Uniform2f(overlay_uniforms.size, float(scene.width), float(scene.height));
    gl::BindVertexArray(overlay_vao);
    for (const Polyline2D& line : scene.lines) {
      line_data.clear();
      const float half = line.width_px / 2;
      for (std::size_t i = 0; i + 1 < line.points.size(); ++i) {
        Eigen::Vector2f p0 = line.points[i], p1 = line.points[i + 1];
        Eigen::Vector2f direction = p1 - p0;
        if (direction.norm() < 1e-6f) continue;
        direction.normalize();
        // Square caps half a width long cover the joints between segments.
        p0 -= direction * half;
        p1 += direction * half;
        const Eigen::Vector2f n = Eigen::Vector2f(-direction.y(), direction.x()) * half;
        const Eigen::Vector2f q[4] = {p0 + n, p0 - n, p1 + n, p1 - n};
        for (int k : {0, 1, 2, 2, 1, 3}) line_data.insert(line_data.end(), {q[k].x(), q[k].y()});
      }
      if (line_data.empty()) continue;
      const Eigen::Vector3f color = linear(line.color);
      gl::Uniform4f(overlay_uniforms.color, color.x(), color.y(), color.z(), 1.0f);
      overlay.upload(line_data);
      gl::DrawArrays(GL_TRIANGLES, 0, GLsizei(line_data.size() / 2));
    }
  }

  void render(const Scene& scene, Pixels& out) {
    if (scene.width < 1 || scene.height < 1 || scene.width > max_size || scene.height > max_size) {
      throw InputError("image size " + std::to_string(scene.width) + "x" +
                       std::to_string(scene.height) + " is outside 1x1 .. " +
                       std::to_string(max_size) + "x" + std::to_string(max_size));
    }
    context->make_current();
    // What both drawings of a transparent frame share, once.
    Frame frame{make_view(scene.camera, scene.width, scene.height), std::nullopt, {}};
    if (scene.ground) {
      frame.plane = make_plane(*scene.ground);
      prepare_shadows(scene, *frame.plane);
    }
    frame.solid = {0, upload_capsules(scene, frame.view)};
    if (!capsule_data.empty()) {
      const Eigen::Vector3f world_up =
          (scene.ground ? scene.ground->up : scene.camera.up).normalized().cast<float>();
      set_figure_uniforms(scene, frame.view, world_up);
    }
    out.width = scene.width;
    out.height = scene.height;
    out.background = {scene.background.r, scene.background.g, scene.background.b};
    // Top row first: drawn upside down.
    draw(scene, frame, false);
    framebuffers.read(out.rgba);
    if (!scene.transparent) return;
    // A transparent frame is the opaque one with the coverage of a second drawing on a
    // clear background as its alpha: the colours then composite back to the opaque render
    // exactly, which colours blended without the background cannot (the figure's
    // highlights saturate over it: 5 levels off at edges; color.h).
    draw(scene, frame, true);
    framebuffers.read(coverage);
    straighten_alpha(out.rgba, coverage, out.background);
  }

  // A frame's view, ground plane and solid capsules (the first `solid` of those uploaded).
  struct Frame {
    View view;
    std::optional<Plane> plane;
    Range solid;
  };

  void draw(const Scene& scene, const Frame& frame, bool clear) {
    framebuffers.begin(scene.width, scene.height);
    const Eigen::Vector3f background = linear(scene.background);
    if (clear) {
      gl::ClearColor(0, 0, 0, 0);
    } else {
      gl::ClearColor(background.x(), background.y(), background.z(), 1);
    }
    gl::ClearDepth(1.0);
    gl::ClearStencil(0);
    gl::Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);

    const View& view = frame.view;
    gl::Enable(GL_BLEND);
    gl::BlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // premultiplied alpha
    gl::DepthMask(GL_FALSE);
    // With the eye below the ground, the ground lies in front of what is above it. Drawn
    // first, over the cleared depth buffer, it would pass every depth test: it gets none.
    const bool ground_in_front =
        frame.plane && frame.plane->up.dot(view.eye.cast<double>()) < frame.plane->height;
    if (frame.plane && !ground_in_front) draw_ground(*scene.ground, *frame.plane, view);
    gl::Enable(GL_DEPTH_TEST);
    gl::DepthFunc(GL_LESS);
    if (frame.solid.count > 0) {
      figure_program.use();
      point_capsules(0);
      gl::DepthMask(GL_TRUE);
      draw_capsules(frame.solid, Covered::at_all);
      gl::DepthMask(GL_FALSE);
    }
    if (ground_in_front) draw_ground(*scene.ground, *frame.plane, view);
    if (!ghosts.empty()) {
      figure_program.use();
      for (std::size_t i = 0; i < ghosts.size(); ++i) draw_ghost(i);
    }
    gl::Disable(GL_DEPTH_TEST);
    if (!scene.lines.empty()) draw_lines(scene);
    gl::Disable(GL_BLEND);
    gl::DepthMask(GL_TRUE);
    gl::check("rendering");
  }
};

Renderer::Renderer(GlBackend backend) : impl_(std::make_unique<Impl>(backend)) {}
Renderer::~Renderer() = default;

void Renderer::render(const Scene& scene, Pixels& out) { impl_->render(scene, out); }

Pixels Renderer::render(const Scene& scene) {
  Pixels out;
  impl_->render(scene, out);
  return out;
}

std::string Renderer::gl_renderer() const { return impl_->context->info().renderer; }
const GlInfo& Renderer::gl_info() const { return impl_->context->info(); }
int Renderer::samples() const { return 1; }

}  // namespace kinema::render
