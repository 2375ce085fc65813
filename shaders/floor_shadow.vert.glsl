#version 330 core
// Rectangles on the ground plane over the shadows' box (renderer.cpp's prepare_shadows),
// the only pixels where a shadow can fall: the part where sharp casters' shadows reach
// (floor_shadow.frag.glsl), and around it, the blurred ones' alone (floor_shadow_map.frag.glsl).
layout(location = 0) in vec2 a_plane;  // plane u, v

uniform mat4 u_view_projection;
uniform vec3 u_origin;  // the plane's point at u = v = 0
uniform vec3 u_axis_u;  // unit, in the plane
uniform vec3 u_axis_v;  // unit, in the plane, u × v = up

out vec2 v_plane;

void main() {
  v_plane = a_plane;
  gl_Position = u_view_projection * vec4(u_origin + a_plane.x * u_axis_u + a_plane.y * u_axis_v, 1.0);
}
