#version 330 core
// Grid lines fixed in the world (so the figure is seen to move over them), fading with
// distance from the centre, and a soft shadow: each capsule projected straight down is a
// blurred 2-D capsule, wider and fainter the higher it is above the ground.
in vec3 v_world;

uniform vec3 u_centre;
uniform vec3 u_axis_u;
uniform vec3 u_axis_v;
uniform float u_fade_radius;
uniform float u_grid_spacing;
uniform vec3 u_line_color;  // linear
uniform float u_shadow_strength;
uniform float u_shadow_falloff;  // height over which a shadow fades, world units

const int max_shadows = 128;
uniform int u_shadow_count;
uniform vec4 u_shadow_a[max_shadows];  // start: plane u, plane v, height, radius
uniform vec4 u_shadow_b[max_shadows];  // end: plane u, plane v, height, opacity
uniform vec4 u_shadow_box;  // plane u, v min and max: no shadow outside (a cheap early out)

out vec4 fragment;

float grid_lines(vec2 cells, float line_width_px) {
  vec2 width = fwidth(cells);
  vec2 distance_px = abs(fract(cells + 0.5) - 0.5) / max(width, vec2(1e-6));
  vec2 line = 1.0 - smoothstep(vec2(line_width_px * 0.5 - 0.5), vec2(line_width_px * 0.5 + 0.5),
                               distance_px);
  // Where cells shrink below a few pixels the lines would alias into moiré: fade them.
  float resolvable = 1.0 - smoothstep(0.15, 0.35, max(width.x, width.y));
  return max(line.x, line.y) * resolvable;
}

void main() {
  vec2 plane = vec2(dot(v_world, u_axis_u), dot(v_world, u_axis_v));
  vec2 centre = vec2(dot(u_centre, u_axis_u), dot(u_centre, u_axis_v));
  float fade = 1.0 - smoothstep(0.3 * u_fade_radius, u_fade_radius, distance(plane, centre));

  vec2 cells = plane / u_grid_spacing;
  float minor = grid_lines(cells, 1.0) * 0.30;
  float major = grid_lines(cells / 5.0, 1.6) * 0.55;
  float line_alpha = max(minor, major) * fade;
  // A faint floor tone under the grid gives the plane a presence between the lines.
  float floor_alpha = 0.05 * fade;
  float grid_alpha = line_alpha + floor_alpha * (1.0 - line_alpha);

  float shadow = 0.0;
  bool near_figure = all(greaterThanEqual(plane, u_shadow_box.xy)) &&
                     all(lessThanEqual(plane, u_shadow_box.zw));
  for (int i = 0; near_figure && i < u_shadow_count; ++i) {
    vec2 a = u_shadow_a[i].xy;
    vec2 b = u_shadow_b[i].xy;
    vec2 ab = b - a;
    float t = clamp(dot(plane - a, ab) / max(dot(ab, ab), 1e-12), 0.0, 1.0);
    float height = max(mix(u_shadow_a[i].z, u_shadow_b[i].z, t), 0.0);
    float radius = u_shadow_a[i].w;
    float blur = 0.6 * radius + 0.45 * height;
    float d = distance(plane, a + t * ab);
    float s = 1.0 - smoothstep(radius - 0.5 * blur, radius + blur, d);
    s *= exp(-height / u_shadow_falloff) * u_shadow_b[i].w;
    shadow = max(shadow, s);
  }
  float shadow_alpha = shadow * u_shadow_strength;

  // Premultiplied: the shadow over the grid.
  vec3 shadow_color = vec3(0.02, 0.02, 0.03);
  vec3 rgb = shadow_color * shadow_alpha + u_line_color * grid_alpha * (1.0 - shadow_alpha);
  float alpha = shadow_alpha + grid_alpha * (1.0 - shadow_alpha);
  fragment = vec4(rgb, alpha);
}
