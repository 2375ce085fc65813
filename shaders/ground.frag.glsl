#version 330 core
// Grid lines fixed in the world (so the figure is seen to move over them), fading with
// distance from the centre, and a faint floor tone. The shadows are drawn over this where
// they fall (shaders/floor_shadow.frag.glsl): llvmpipe runs both sides of a branch, so
// shadow code here cost every pixel of the ground.
in vec2 v_plane;

uniform vec2 u_centre;  // plane u, v of the fade's centre
uniform float u_fade_radius;
uniform float u_grid_spacing;
uniform vec3 u_line_color;  // linear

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
  float fade = 1.0 - smoothstep(0.3 * u_fade_radius, u_fade_radius, distance(v_plane, u_centre));
  vec2 cells = v_plane / u_grid_spacing;
  float minor = grid_lines(cells, 1.0) * 0.30;
  float major = grid_lines(cells / 5.0, 1.6) * 0.55;
  float line_alpha = max(minor, major) * fade;
  // A faint floor tone under the grid gives the plane a presence between the lines.
  float floor_alpha = 0.05 * fade;
  float grid_alpha = line_alpha + floor_alpha * (1.0 - line_alpha);
  fragment = vec4(u_line_color * grid_alpha, grid_alpha);  // premultiplied
}
