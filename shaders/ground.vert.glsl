#version 330 core
// A square on the ground plane, centred on the fade centre; the fragment shader draws the
// grid and the shadow procedurally, so the square is the only geometry.
layout(location = 0) in vec2 a_corner;  // -1..1

uniform mat4 u_view_projection;
uniform vec3 u_centre;
uniform vec3 u_axis_u;  // unit, in the plane
uniform vec3 u_axis_v;  // unit, in the plane, u × v = up
uniform float u_fade_radius;

out vec3 v_world;

void main() {
  v_world = u_centre + (a_corner.x * u_axis_u + a_corner.y * u_axis_v) * u_fade_radius;
  gl_Position = u_view_projection * vec4(v_world, 1.0);
}
