#version 330 core
// One caster's shadow into the shadow map, blended with GL_MAX: where shadows overlap the
// strongest counts. The same shadow as shaders/floor_shadow.frag.glsl computes exactly.
in vec2 v_plane;
flat in vec4 v_start;  // plane u, plane v, height, radius
flat in vec4 v_end;    // plane u, plane v, height, opacity

uniform float u_shadow_falloff;

out vec4 fragment;

void main() {
  vec2 a = v_start.xy;
  vec2 ab = v_end.xy - a;
  float t = clamp(dot(v_plane - a, ab) / max(dot(ab, ab), 1e-12), 0.0, 1.0);
  float height = max(mix(v_start.z, v_end.z, t), 0.0);
  float radius = v_start.w;
  float blur = 0.6 * radius + 0.45 * height;
  float d = distance(v_plane, a + t * ab);
  float s = 1.0 - smoothstep(radius - 0.5 * blur, radius + blur, d);
  fragment = vec4(s * exp(-height / u_shadow_falloff) * v_end.w);
}
