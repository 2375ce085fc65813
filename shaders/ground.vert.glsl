#version 330 core
// A polygon on the ground plane around the disc where the grid has not faded out; the
// fragment shader draws the grid procedurally, so the polygon is the only geometry.
layout(location = 0) in vec2 a_corner;  // around the unit circle

uniform mat4 u_view_projection;
uniform vec3 u_origin;  // the plane's point at u = v = 0
uniform vec3 u_axis_u;  // unit, in the plane
uniform vec3 u_axis_v;  // unit, in the plane, u × v = up
uniform vec2 u_centre;  // plane u, v of the fade's centre
uniform float u_fade_radius;

out vec2 v_plane;

void main() {
  v_plane = u_centre + a_corner * u_fade_radius;
  gl_Position = u_view_projection * vec4(u_origin + v_plane.x * u_axis_u + v_plane.y * u_axis_v, 1.0);
}
