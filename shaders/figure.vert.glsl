#version 330 core
// One instance per capsule (a bone, or a joint: a capsule whose ends coincide), drawn as a
// ray-cast impostor: this places a screen-aligned rectangle around the capsule's image,
// and figure.frag.glsl finds the exact surface inside it. The rectangle bounds both end
// spheres' images (so every sphere along the axis), grown by two pixels for the
// anti-aliased edge, which reaches half a pixel beyond the silhouette.
layout(location = 0) in vec2 a_corner;  // -1..1: x along the capsule's image, y across
layout(location = 1) in vec4 i_start_radius;
layout(location = 2) in vec3 i_end;
layout(location = 3) in vec4 i_color;  // linear RGB, alpha = figure opacity

uniform mat4 u_view_projection;
uniform vec3 u_eye;
uniform vec2 u_half_size;  // half the viewport, pixels
uniform float u_focal;     // the projection's 1 / tan(fov / 2)
uniform vec3 u_ray_centre;  // the view ray through the screen's centre (the view direction)
uniform vec3 u_ray_x;       // added per unit of x in normalised device coordinates
uniform vec3 u_ray_y;       // the same for y
uniform bool u_orthographic;  // parallel rays: u_ray_x, u_ray_y are 0, the starts move instead
uniform vec3 u_origin_x;      // orthographic: the ray's start moves this per unit of x from u_eye
uniform vec3 u_origin_y;      // the same for y

out vec3 v_ray;  // the pixel's view ray: linear in device coordinates, so interpolated exactly
out vec3 v_origin;  // orthographic: where the pixel's ray starts (likewise linear)
flat out vec3 v_start;
flat out vec3 v_axis;  // end - start
flat out float v_radius;
flat out vec4 v_color;

void main() {
  vec3 start = i_start_radius.xyz;
  float radius = i_start_radius.w;
  vec4 a = u_view_projection * vec4(start, 1.0);
  vec4 b = u_view_projection * vec4(i_end, 1.0);
  // clip w is the depth in front of the eye. A sphere of radius r at depth w and angle
  // theta off the view axis looks at most f r / ((w - r) cos theta) half-heights wide
  // (10% more for the ellipse's offset).
  float nearest = min(a.w, b.w) - radius;
  vec2 corner;
  if (u_orthographic) {
    // A sphere of radius r is r / half height half-heights wide at any depth.
    float reach = u_focal * radius * u_half_size.y + 2.0;
    vec2 pa = a.xy * u_half_size, pb = b.xy * u_half_size;  // pixels (w is 1)
    float len = length(pb - pa);
    vec2 along = len > 1e-3 ? (pb - pa) / len : vec2(1.0, 0.0);
    vec2 across = vec2(-along.y, along.x);
    vec2 pixel = (a_corner.x < 0.0 ? pa : pb) + reach * (a_corner.x * along + a_corner.y * across);
    corner = pixel / u_half_size;
  } else if (nearest > 1e-3 * radius) {
    float obliquity = max(length(start - u_eye) / a.w, length(i_end - u_eye) / b.w);
    float reach = 1.1 * u_focal * radius * obliquity / nearest * u_half_size.y + 2.0;
    vec2 pa = a.xy / a.w * u_half_size, pb = b.xy / b.w * u_half_size;  // pixels
    float len = length(pb - pa);
    vec2 along = len > 1e-3 ? (pb - pa) / len : vec2(1.0, 0.0);
    vec2 across = vec2(-along.y, along.x);
    vec2 pixel = (a_corner.x < 0.0 ? pa : pb) + reach * (a_corner.x * along + a_corner.y * across);
    corner = pixel / u_half_size;
  } else {
    corner = a_corner;  // reaching behind the eye: the whole screen
  }
  v_ray = u_ray_centre + corner.x * u_ray_x + corner.y * u_ray_y;
  v_origin = u_eye + corner.x * u_origin_x + corner.y * u_origin_y;
  v_start = start;
  v_axis = i_end - start;
  v_radius = radius;
  v_color = i_color;
  gl_Position = vec4(corner, 0.0, 1.0);  // the depth is the fragment shader's
}
