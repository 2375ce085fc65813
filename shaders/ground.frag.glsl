#version 330 core
// Grid lines fixed in the world (so the figure is seen to move over them), fading with
// distance from the centre, and a soft shadow: each capsule projected straight down is a
// blurred 2-D capsule, wider and fainter the higher it is above the ground; where shadows
// overlap (a bone and its joint) the strongest counts, as if all were one shape.
//
// Shadows are computed where they fall, and no finer than they need (renderer.cpp sorts
// the casters): a caster blurred over at least 12 texels of the shadow map (a 64x64
// texture over the shadows' box) was drawn into it (shaders/shadow.frag.glsl) and is
// sampled here; a sharper one, near the floor, is computed here exactly, for the casters
// whose shadow reaches this pixel's tile of the box.
in vec2 v_plane;

uniform vec2 u_centre;  // plane u, v of the fade's centre
uniform float u_fade_radius;
uniform float u_grid_spacing;
uniform vec3 u_line_color;  // linear
uniform float u_shadow_strength;
uniform float u_shadow_falloff;  // height over which a shadow fades, world units

const int max_casters = 128;
uniform vec4 u_caster_start[max_casters];  // plane u, plane v, height, radius
uniform vec4 u_caster_end[max_casters];    // plane u, plane v, height, opacity
const int max_tiles = 64;
uniform int u_tiles;        // per side of the box: 1, 2, 4 or 8
uniform vec4 u_shadow_box;  // plane u, v of the box's corner; tiles per unit of u, v
uniform ivec2 u_tile_lists[max_tiles];  // first entry and count in u_tile_casters
const int max_entries = 1024;
uniform ivec4 u_tile_casters[max_entries / 4];  // caster indices, four to an element
uniform sampler2D u_shadow_map;  // over the box; the strongest blurred shadow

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

float shadow_at(vec2 plane) {
  vec2 tile = (plane - u_shadow_box.xy) * u_shadow_box.zw;
  if (any(lessThan(tile, vec2(0.0))) || any(greaterThanEqual(tile, vec2(float(u_tiles))))) {
    return 0.0;
  }
  float shadow = textureLod(u_shadow_map, tile / float(u_tiles), 0.0).r;
  ivec2 list = u_tile_lists[int(tile.y) * u_tiles + int(tile.x)];
  for (int k = list.x; k < list.x + list.y; ++k) {
    int i = u_tile_casters[k >> 2][k & 3];
    vec2 a = u_caster_start[i].xy;
    vec2 ab = u_caster_end[i].xy - a;
    float t = clamp(dot(plane - a, ab) / max(dot(ab, ab), 1e-12), 0.0, 1.0);
    float height = max(mix(u_caster_start[i].z, u_caster_end[i].z, t), 0.0);
    float radius = u_caster_start[i].w;
    float blur = 0.6 * radius + 0.45 * height;
    float d = distance(plane, a + t * ab);
    float s = 1.0 - smoothstep(radius - 0.5 * blur, radius + blur, d);
    shadow = max(shadow, s * exp(-height / u_shadow_falloff) * u_caster_end[i].w);
  }
  return shadow;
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
  float shadow_alpha = shadow_at(v_plane) * u_shadow_strength;

  // Premultiplied: the shadow over the grid.
  vec3 shadow_color = vec3(0.02, 0.02, 0.03);
  vec3 rgb = shadow_color * shadow_alpha + u_line_color * grid_alpha * (1.0 - shadow_alpha);
  float alpha = shadow_alpha + grid_alpha * (1.0 - shadow_alpha);
  fragment = vec4(rgb, alpha);
}
