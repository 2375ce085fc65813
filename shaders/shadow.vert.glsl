#version 330 core
// One instance per blurred shadow caster, drawn into the shadow map: a 64x64 texture over
// the shadows' box on the ground plane (see renderer.cpp). The rectangle holds the
// caster's footprint, its capsule projected straight down grown by radius and blur.
layout(location = 0) in vec2 a_corner;  // -1..1: x along the footprint, y across
layout(location = 1) in vec4 i_start;   // plane u, plane v, height above the plane, radius
layout(location = 2) in vec4 i_end;     // plane u, plane v, height above the plane, opacity

uniform vec4 u_shadow_box;  // plane u, v of the box's corner; 1 / its width, height

out vec2 v_plane;
flat out vec4 v_start;
flat out vec4 v_end;

void main() {
  vec2 a = i_start.xy, b = i_end.xy;
  float len = length(b - a);
  vec2 along = len > 1e-6 ? (b - a) / len : vec2(1.0, 0.0);
  vec2 across = vec2(-along.y, along.x);
  float reach = 1.6 * i_start.w + 0.45 * max(i_start.z, i_end.z);  // radius + blur
  vec2 plane = (a_corner.x < 0.0 ? a : b) + reach * (a_corner.x * along + a_corner.y * across);
  v_plane = plane;
  v_start = i_start;
  v_end = i_end;
  gl_Position = vec4((plane - u_shadow_box.xy) * u_shadow_box.zw * 2.0 - 1.0, 0.0, 1.0);
}
