#version 330 core
// Linear-light shading: a key light, a sky/ground hemisphere ambient and a soft highlight.
// The framebuffer is sRGB, so the colour is encoded once when it is stored.
in vec3 v_normal;
in vec3 v_world;
in vec4 v_color;

uniform vec3 u_eye;
uniform vec3 u_up;
uniform vec3 u_light_direction;  // unit, towards the light

out vec4 fragment;

void main() {
  vec3 n = normalize(v_normal);
  vec3 to_eye = normalize(u_eye - v_world);
  float key = max(dot(n, u_light_direction), 0.0);
  // Hemisphere ambient: surfaces facing up see the sky, facing down the floor.
  float sky = 0.5 + 0.5 * dot(n, u_up);
  vec3 ambient = mix(vec3(0.16, 0.15, 0.14), vec3(0.34, 0.36, 0.40), sky);
  // A rim term lifts the silhouette off the background.
  float rim = pow(1.0 - max(dot(n, to_eye), 0.0), 3.0) * 0.25;
  vec3 half_vector = normalize(u_light_direction + to_eye);
  float highlight = pow(max(dot(n, half_vector), 0.0), 40.0) * 0.22;
  vec3 albedo = v_color.rgb;
  vec3 color = albedo * (ambient + 0.95 * key + rim) + vec3(highlight);
  // Premultiplied alpha: the blend is (ONE, ONE_MINUS_SRC_ALPHA) throughout.
  fragment = vec4(color * v_color.a, v_color.a);
}
