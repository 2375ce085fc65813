#version 330 core
// A rectangle on the ground plane over the shadows' box (renderer.cpp's prepare_shadows):
// the only pixels where a shadow can fall.
layout(location = 0) in vec2 a_corner;  // -1..1

uniform mat4 u_view_projection;
uniform vec3 u_origin;  // the plane's point at u = v = 0
uniform vec3 u_axis_u;  // unit, in the plane
uniform vec3 u_axis_v;  // unit, in the plane, u × v = up
uniform int u_tiles;        // per side of the box: 1, 2, 4, 8 or 16
uniform vec4 u_shadow_box;  // plane u, v of the box's corner; tiles per unit of u, v

out vec2 v_plane;

void main() {
  v_plane = u_shadow_box.xy + (0.5 * a_corner + 0.5) * float(u_tiles) / u_shadow_box.zw;
  gl_Position = u_view_projection * vec4(u_origin + v_plane.x * u_axis_u + v_plane.y * u_axis_v, 1.0);
}
