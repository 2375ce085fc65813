#version 330 core
// The floor's shadow where only blurred casters reach: the shadow map's (renderer.cpp's
// fill_shadow_map), over the grid. Where sharp ones reach too, floor_shadow.frag.glsl.
in vec2 v_plane;

uniform float u_shadow_strength;
uniform vec3 u_shadow_color;  // linear
uniform vec4 u_map_box;       // plane u, v of the map's corner; 1 / its size in u, v
uniform sampler2D u_shadow_map;

out vec4 fragment;

void main() {
  float shadow = textureLod(u_shadow_map, (v_plane - u_map_box.xy) * u_map_box.zw, 0.0).r;
  float alpha = shadow * u_shadow_strength;
  fragment = vec4(u_shadow_color * alpha, alpha);  // premultiplied
}
