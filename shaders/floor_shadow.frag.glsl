#version 330 core
// A soft shadow on the ground, over the grid: each capsule projected straight down is a
// blurred 2-D capsule, wider and fainter the higher it is above the ground; where shadows
// overlap (a bone and its joint) the strongest counts, as if all were one shape.
//
// Shadows are computed no finer than they need (renderer.cpp sorts the casters): a caster
// blurred over at least 6 texels of the shadow map (a 32x32 texture over the shadows'
// box) was computed into it (renderer.cpp's fill_shadow_map) and is sampled here; a
// sharper one, near the floor, is computed here exactly, for the casters whose shadow
// reaches this pixel's tile of the sharp casters' box. Outside that box, only the map is
// sampled (floor_shadow_map.frag.glsl): llvmpipe's fetch of a pixel's tile list, an index
// that varies from pixel to pixel, cost as much as the casters' loop.
in vec2 v_plane;

uniform float u_shadow_strength;
uniform float u_shadow_falloff;  // height over which a shadow fades, world units
uniform vec3 u_shadow_color;     // linear

const int max_casters = 128;
uniform vec4 u_caster_start[max_casters];  // plane u, plane v, height, radius
uniform vec4 u_caster_end[max_casters];    // plane u, plane v, height, opacity
const int max_tiles = 256;
uniform int u_tiles;        // per side of the sharp casters' box: 1, 2, 4, 8 or 16
uniform vec4 u_shadow_box;  // plane u, v of that box's corner; tiles per unit of u, v
uniform ivec2 u_tile_lists[max_tiles];  // first entry and count in u_tile_casters
const int max_entries = 1024;
uniform ivec4 u_tile_casters[max_entries / 4];  // caster indices, four to an element
uniform vec4 u_map_box;          // plane u, v of the shadow map's corner; 1 / its size
uniform sampler2D u_shadow_map;  // the strongest blurred shadow

out vec4 fragment;

void main() {
  // Inside the box by construction; the clamp keeps the rectangle's last row and column.
  vec2 tile = clamp((v_plane - u_shadow_box.xy) * u_shadow_box.zw, vec2(0.0),
                    vec2(float(u_tiles) - 1e-3));
  float shadow = textureLod(u_shadow_map, (v_plane - u_map_box.xy) * u_map_box.zw, 0.0).r;
  ivec2 list = u_tile_lists[int(tile.y) * u_tiles + int(tile.x)];
  for (int k = list.x; k < list.x + list.y; ++k) {
    int i = u_tile_casters[k >> 2][k & 3];
    vec2 a = u_caster_start[i].xy;
    vec2 ab = u_caster_end[i].xy - a;
    float t = clamp(dot(v_plane - a, ab) / max(dot(ab, ab), 1e-12), 0.0, 1.0);
    float height = max(mix(u_caster_start[i].z, u_caster_end[i].z, t), 0.0);
    float radius = u_caster_start[i].w;
    float blur = 0.6 * radius + 0.45 * height;
    float d = distance(v_plane, a + t * ab);
    float s = 1.0 - smoothstep(radius - 0.5 * blur, radius + blur, d);
    shadow = max(shadow, s * exp(-height / u_shadow_falloff) * u_caster_end[i].w);
  }
  float alpha = shadow * u_shadow_strength;
  fragment = vec4(u_shadow_color * alpha, alpha);  // premultiplied
}
