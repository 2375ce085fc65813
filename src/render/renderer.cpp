#include "kinema/render/renderer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "context.h"
#include "framebuffer.h"
#include "gl.h"
#include "kinema/error.h"
#include "mesh.h"
#include "shader.h"

namespace kinema::render {
namespace {

constexpr int max_shadow_casters = 128;  // shaders/ground.frag.glsl's max_shadows

// Per instance: start.xyz, radius, end.xyz, colour rgba (linear, alpha = opacity).
constexpr int floats_per_instance = 11;

Eigen::Vector3f linear(const Color& c) {
  return {float(srgb_to_linear(c.r)), float(srgb_to_linear(c.g)), float(srgb_to_linear(c.b))};
}

struct View {
  Eigen::Matrix4f view_projection;
  Eigen::Vector3f eye, right, up, back;  // camera frame in world space
};

View make_view(const Camera& camera, double aspect) {
  const Eigen::Vector3d forward = (camera.target - camera.eye).normalized();
  const Eigen::Vector3d right = forward.cross(camera.up).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = right.transpose();
  view.block<1, 3>(1, 0) = up.transpose();
  view.block<1, 3>(2, 0) = -forward.transpose();
  view.block<3, 1>(0, 3) = -view.block<3, 3>(0, 0) * camera.eye;

  const double f = 1.0 / std::tan(camera.fov_y_deg * std::numbers::pi / 360.0);
  const double n = camera.near_distance, far = camera.far_distance;
  Eigen::Matrix4d projection = Eigen::Matrix4d::Zero();
  projection(0, 0) = f / aspect;
  projection(1, 1) = f;
  projection(2, 2) = (far + n) / (n - far);
  projection(2, 3) = 2.0 * far * n / (n - far);
  projection(3, 2) = -1.0;
  return {(projection * view).cast<float>(), camera.eye.cast<float>(), right.cast<float>(),
          up.cast<float>(), (-forward).cast<float>()};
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

}  // namespace

struct Renderer::Impl {
  GlContext context;
  ShaderProgram figure_program{"figure.vert.glsl", "figure.frag.glsl"};
  ShaderProgram ground_program{"ground.vert.glsl", "ground.frag.glsl"};
  ShaderProgram overlay_program{"overlay.vert.glsl", "overlay.frag.glsl"};
  Framebuffers framebuffers{std::min(4, max_samples())};

  GLuint capsule_vao = 0, capsule_vertices = 0, capsule_indices = 0, instances = 0;
  GLsizei capsule_index_count = 0;
  std::size_t instance_capacity = 0;  // floats
  GLuint ground_vao = 0, ground_vertices = 0;
  GLuint overlay_vao = 0, overlay_vertices = 0;

  std::vector<float> instance_data;  // reused between frames
  std::vector<std::uint8_t> bottom_up;

  static int max_samples() {
    GLint samples = 0;
    gl::GetIntegerv(GL_MAX_SAMPLES, &samples);
    return std::max(1, int(samples));
  }

  Impl() {
    make_capsule();
    make_ground();
    gl::GenVertexArrays(1, &overlay_vao);
    gl::BindVertexArray(overlay_vao);
    gl::GenBuffers(1, &overlay_vertices);
    gl::BindBuffer(GL_ARRAY_BUFFER, overlay_vertices);
    gl::EnableVertexAttribArray(0);
    gl::VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
    gl::BindVertexArray(0);
    gl::check("creating meshes");
  }

  ~Impl() {
    const GLuint buffers[] = {capsule_vertices, capsule_indices, instances, ground_vertices,
                              overlay_vertices};
    gl::DeleteBuffers(5, buffers);
    const GLuint arrays[] = {capsule_vao, ground_vao, overlay_vao};
    gl::DeleteVertexArrays(3, arrays);
  }

  void make_capsule() {
    const CapsuleMesh mesh = make_capsule_mesh();
    capsule_index_count = GLsizei(mesh.indices.size());
    gl::GenVertexArrays(1, &capsule_vao);
    gl::BindVertexArray(capsule_vao);
    gl::GenBuffers(1, &capsule_vertices);
    gl::BindBuffer(GL_ARRAY_BUFFER, capsule_vertices);
    gl::BufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.vertices.size() * sizeof(float)),
                   mesh.vertices.data(), GL_STATIC_DRAW);
    const GLsizei stride = CapsuleMesh::floats_per_vertex * sizeof(float);
    gl::EnableVertexAttribArray(0);
    gl::VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
    gl::EnableVertexAttribArray(1);
    gl::VertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, stride,
                            reinterpret_cast<const void*>(3 * sizeof(float)));
    gl::GenBuffers(1, &capsule_indices);
    gl::BindBuffer(GL_ELEMENT_ARRAY_BUFFER, capsule_indices);
    gl::BufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.indices.size() * sizeof(std::uint32_t)),
                   mesh.indices.data(), GL_STATIC_DRAW);

    gl::GenBuffers(1, &instances);
    gl::BindBuffer(GL_ARRAY_BUFFER, instances);
    const GLsizei instance_stride = floats_per_instance * sizeof(float);
    const int sizes[] = {4, 3, 4};
    int offset = 0;
    for (int i = 0; i < 3; ++i) {
      gl::EnableVertexAttribArray(2 + i);
      gl::VertexAttribPointer(2 + i, sizes[i], GL_FLOAT, GL_FALSE, instance_stride,
                              reinterpret_cast<const void*>(offset * sizeof(float)));
      gl::VertexAttribDivisor(2 + i, 1);
      offset += sizes[i];
    }
    gl::BindVertexArray(0);
  }

  void make_ground() {
    const float corners[] = {-1, -1, 1, -1, -1, 1, 1, 1};  // a triangle strip
    gl::GenVertexArrays(1, &ground_vao);
    gl::BindVertexArray(ground_vao);
    gl::GenBuffers(1, &ground_vertices);
    gl::BindBuffer(GL_ARRAY_BUFFER, ground_vertices);
    gl::BufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
    gl::EnableVertexAttribArray(0);
    gl::VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
    gl::BindVertexArray(0);
  }

  // Uploads the capsules of `figure` and returns how many instances there are.
  GLsizei upload(const Figure& figure) {
    instance_data.clear();
    for (const Capsule& capsule : figure.capsules) {
      const Eigen::Vector3f color = linear(capsule.color);
      instance_data.insert(
          instance_data.end(),
          {capsule.start.x(), capsule.start.y(), capsule.start.z(), capsule.radius, capsule.end.x(),
           capsule.end.y(), capsule.end.z(), color.x(), color.y(), color.z(), figure.opacity});
    }
    gl::BindBuffer(GL_ARRAY_BUFFER, instances);
    if (instance_data.size() > instance_capacity) {
      instance_capacity = std::max<std::size_t>(instance_data.size(), 2 * instance_capacity);
      gl::BufferData(GL_ARRAY_BUFFER, GLsizeiptr(instance_capacity * sizeof(float)), nullptr,
                     GL_DYNAMIC_DRAW);
    }
    gl::BufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(instance_data.size() * sizeof(float)),
                      instance_data.data());
    return GLsizei(figure.capsules.size());
  }

  void draw_figure(const Figure& figure, const View& view, const Eigen::Vector3f& world_up) {
    const GLsizei count = upload(figure);
    if (count == 0) return;
    figure_program.use();
    gl::UniformMatrix4fv(figure_program.uniform("u_view_projection"), 1, GL_FALSE,
                         view.view_projection.data());
    gl::Uniform3f(figure_program.uniform("u_eye"), view.eye.x(), view.eye.y(), view.eye.z());
    gl::Uniform3f(figure_program.uniform("u_up"), world_up.x(), world_up.y(), world_up.z());
    // The key light moves with the camera (above, to the left, in front), so the figure is
    // lit the same from every azimuth.
    const Eigen::Vector3f light =
        (-0.45f * view.right + 0.85f * world_up + 0.55f * view.back).normalized();
    gl::Uniform3f(figure_program.uniform("u_light_direction"), light.x(), light.y(), light.z());
    gl::BindVertexArray(capsule_vao);
    gl::Enable(GL_CULL_FACE);
    gl::CullFace(GL_BACK);
    if (figure.opacity >= 1.0f) {
      gl::DrawElementsInstanced(GL_TRIANGLES, capsule_index_count, GL_UNSIGNED_INT, nullptr, count);
    } else {
      // A ghost: depth first, then colour where it is the front-most surface, so its own
      // overlapping capsules do not stack up into darker patches.
      gl::ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
      gl::DrawElementsInstanced(GL_TRIANGLES, capsule_index_count, GL_UNSIGNED_INT, nullptr, count);
      gl::ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      gl::DepthMask(GL_FALSE);
      gl::DepthFunc(GL_LEQUAL);
      gl::DrawElementsInstanced(GL_TRIANGLES, capsule_index_count, GL_UNSIGNED_INT, nullptr, count);
      gl::DepthFunc(GL_LESS);
      gl::DepthMask(GL_TRUE);
    }
    gl::Disable(GL_CULL_FACE);
  }

  void draw_ground(const Scene& scene, const View& view) {
    const Ground& ground = *scene.ground;
    Eigen::Vector3d up = ground.up.normalized(), axis_u, axis_v;
    ground_axes(up, axis_u, axis_v);
    const double plane_height = up.dot(ground.centre);

    // Shadow casters: every capsule of every figure, fainter for ghosts, leaving out those
    // too high above the floor to leave a visible mark.
    double tallest = 0.0;
    for (const Figure& figure : scene.figures) {
      for (const Capsule& capsule : figure.capsules) {
        tallest = std::max({tallest, up.dot(capsule.start.cast<double>()) - plane_height,
                            up.dot(capsule.end.cast<double>()) - plane_height});
      }
    }
    // A body a quarter of the figure's height above the floor casts a shadow e times fainter
    // than one touching it.
    const double falloff = std::max(0.25 * tallest, 1e-6);
    std::vector<float> a, b;
    Eigen::Vector2d box_min(1e300, 1e300), box_max(-1e300, -1e300);
    for (const Figure& figure : scene.figures) {
      for (const Capsule& capsule : figure.capsules) {
        if (int(a.size()) / 4 >= max_shadow_casters) break;
        const Eigen::Vector3d s = capsule.start.cast<double>(), e = capsule.end.cast<double>();
        const double hs = std::max(0.0, up.dot(s) - plane_height - capsule.radius);
        const double he = std::max(0.0, up.dot(e) - plane_height - capsule.radius);
        if (std::exp(-std::min(hs, he) / falloff) * figure.opacity < 0.01) continue;
        a.insert(a.end(), {float(axis_u.dot(s)), float(axis_v.dot(s)), float(hs), capsule.radius});
        b.insert(b.end(), {float(axis_u.dot(e)), float(axis_v.dot(e)), float(he), figure.opacity});
        // The shader's reach: radius + blur, blur = 0.6 radius + 0.45 height.
        const double reach = 1.6 * capsule.radius + 0.45 * std::max(hs, he);
        for (const Eigen::Vector3d& p : {s, e}) {
          const Eigen::Vector2d q(axis_u.dot(p), axis_v.dot(p));
          box_min = box_min.cwiseMin(q - Eigen::Vector2d::Constant(reach));
          box_max = box_max.cwiseMax(q + Eigen::Vector2d::Constant(reach));
        }
      }
    }
    ground_program.use();
    const auto u3 = [&](const char* name, const Eigen::Vector3d& value) {
      gl::Uniform3f(ground_program.uniform(name), float(value.x()), float(value.y()),
                    float(value.z()));
    };
    gl::UniformMatrix4fv(ground_program.uniform("u_view_projection"), 1, GL_FALSE,
                         view.view_projection.data());
    u3("u_centre", ground.centre);
    u3("u_axis_u", axis_u);
    u3("u_axis_v", axis_v);
    u3("u_line_color", linear(ground.line_color).cast<double>());
    gl::Uniform1f(ground_program.uniform("u_fade_radius"), float(ground.fade_radius));
    gl::Uniform1f(ground_program.uniform("u_grid_spacing"), float(ground.grid_spacing));
    gl::Uniform1f(ground_program.uniform("u_shadow_strength"), ground.shadow_strength);
    gl::Uniform1f(ground_program.uniform("u_shadow_falloff"), float(falloff));
    gl::Uniform4f(ground_program.uniform("u_shadow_box"), float(box_min.x()), float(box_min.y()),
                  float(box_max.x()), float(box_max.y()));
    const GLsizei casters = GLsizei(a.size() / 4);
    gl::Uniform1i(ground_program.uniform("u_shadow_count"), casters);
    if (casters > 0) {
      gl::Uniform4fv(ground_program.uniform("u_shadow_a"), casters, a.data());
      gl::Uniform4fv(ground_program.uniform("u_shadow_b"), casters, b.data());
    }
    // Tested against the figures' depth, but never hiding them: the plane is below.
    gl::DepthMask(GL_FALSE);
    gl::BindVertexArray(ground_vao);
    gl::DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    gl::DepthMask(GL_TRUE);
  }

  void draw_lines(const Scene& scene) {
    gl::Disable(GL_DEPTH_TEST);
    overlay_program.use();
    gl::Uniform2f(overlay_program.uniform("u_size"), float(scene.width), float(scene.height));
    gl::BindVertexArray(overlay_vao);
    gl::BindBuffer(GL_ARRAY_BUFFER, overlay_vertices);
    std::vector<float> triangles;
    for (const Polyline2D& line : scene.lines) {
      triangles.clear();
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
        for (int k : {0, 1, 2, 2, 1, 3}) triangles.insert(triangles.end(), {q[k].x(), q[k].y()});
      }
      if (triangles.empty()) continue;
      const Eigen::Vector3f color = linear(line.color);
      gl::Uniform4f(overlay_program.uniform("u_color"), color.x(), color.y(), color.z(), 1.0f);
      gl::BufferData(GL_ARRAY_BUFFER, GLsizeiptr(triangles.size() * sizeof(float)),
                     triangles.data(), GL_STREAM_DRAW);
      gl::DrawArrays(GL_TRIANGLES, 0, GLsizei(triangles.size() / 2));
    }
    gl::Enable(GL_DEPTH_TEST);
  }

  void render(const Scene& scene, Pixels& out) {
    if (scene.width < 1 || scene.height < 1 || scene.width > max_size || scene.height > max_size) {
      throw InputError("image size " + std::to_string(scene.width) + "x" +
                       std::to_string(scene.height) + " is outside 1x1 .. 16384x16384");
    }
    context.make_current();
    framebuffers.begin(scene.width, scene.height);
    gl::Enable(GL_FRAMEBUFFER_SRGB);
    const Eigen::Vector3f background = linear(scene.background);
    if (scene.transparent) {
      gl::ClearColor(0, 0, 0, 0);
    } else {
      gl::ClearColor(background.x(), background.y(), background.z(), 1);
    }
    gl::ClearDepth(1.0);
    gl::Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl::Enable(GL_DEPTH_TEST);
    gl::DepthFunc(GL_LESS);
    gl::Enable(GL_BLEND);
    gl::BlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // premultiplied alpha everywhere

    const View view = make_view(scene.camera, double(scene.width) / scene.height);
    const Eigen::Vector3f world_up =
        (scene.ground ? scene.ground->up : scene.camera.up).normalized().cast<float>();
    // Solid figures, then the ground blended over the background (behind them), then
    // ghosts over both, then the 2-D overlay.
    for (const Figure& figure : scene.figures) {
      if (figure.opacity >= 1.0f) draw_figure(figure, view, world_up);
    }
    if (scene.ground) draw_ground(scene, view);
    for (const Figure& figure : scene.figures) {
      if (figure.opacity < 1.0f && figure.opacity > 0.0f) draw_figure(figure, view, world_up);
    }
    if (!scene.lines.empty()) draw_lines(scene);
    gl::check("rendering");

    framebuffers.resolve_and_read(bottom_up);
    out.width = scene.width;
    out.height = scene.height;
    out.rgba.resize(bottom_up.size());
    const std::size_t row = std::size_t(scene.width) * 4;
    for (int y = 0; y < scene.height; ++y) {
      std::memcpy(out.rgba.data() + row * y, bottom_up.data() + row * (scene.height - 1 - y), row);
    }
    if (scene.transparent) unpremultiply(out);
  }

  // The framebuffer holds premultiplied linear colour, sRGB-encoded. Image files want
  // straight alpha: decode, divide, encode.
  static void unpremultiply(Pixels& pixels) {
    for (std::size_t i = 0; i < pixels.rgba.size(); i += 4) {
      const int alpha = pixels.rgba[i + 3];
      if (alpha == 0 || alpha == 255) continue;
      for (int c = 0; c < 3; ++c) {
        const double value = srgb_to_linear(pixels.rgba[i + c] / 255.0) * 255.0 / alpha;
        pixels.rgba[i + c] = std::uint8_t(std::lround(linear_to_srgb(value) * 255.0));
      }
    }
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;

void Renderer::render(const Scene& scene, Pixels& out) { impl_->render(scene, out); }

Pixels Renderer::render(const Scene& scene) {
  Pixels out;
  impl_->render(scene, out);
  return out;
}

std::string Renderer::gl_renderer() const { return impl_->context.renderer_name(); }
int Renderer::samples() const { return impl_->framebuffers.samples(); }

}  // namespace kinema::render
