#version 330 core
// One instance per capsule (a bone, or a joint: a capsule whose ends coincide), drawn as a
// ray-cast impostor: this places a screen-aligned rectangle around the capsule's image,
// and figure.frag.glsl finds the exact surface inside it. The capsule's image is the convex
// hull of its end spheres' images, so the rectangle along the bone's image that bounds both
// spheres' images exactly bounds it; grown by one pixel for the anti-aliased edge, which
// reaches half a pixel beyond the silhouette (half a pixel of margin left 8 partly covered
// pixels out in 13 frames of the CMU walk). llvmpipe runs the whole fragment shader for every
// pixel of the rectangle, so a looser one (1.1 radii and 2 pixels of each end's centre) was
// slower (bench/RESULTS.md, "Capsules in one pass, back to front").
layout(location = 0) in vec2 a_corner;  // -1..1: x along the capsule's image, y across
layout(location = 1) in vec4 i_start_radius;
layout(location = 2) in vec3 i_end;
layout(location = 3) in vec4 i_color;  // linear RGB, alpha = figure opacity

uniform mat3 u_view_rotation;  // world to view space (x right, y up, z back)
uniform vec2 u_device_scale;   // device x, y per unit of view x / -z, y / -z (orthographic: x, y)
uniform vec3 u_eye;
uniform vec2 u_half_size;  // half the viewport, pixels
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

const float margin_px = 1.0;

// The interval that the image of a sphere (view-space centre (x, depth), radius r: depth > r
// in front of the eye) covers along an axis of the image plane at unit depth, x being the
// centre's coordinate along that axis: the image coordinates of the two planes through the
// eye that contain the perpendicular axis and touch the sphere (Mara and McGuire, "2D
// polyhedral bounds of a clipped, perspective-projected 3D sphere", 2013). False when a
// touching plane is not in front of the eye.
bool sphere_extent(float x, float depth, float r, out vec2 extent) {
  float t2 = x * x + depth * depth - r * r;
  if (t2 <= 0.0) return false;
  float t = sqrt(t2);
  float low = depth * t + x * r, high = depth * t - x * r;  // the two planes' depths (x L^2)
  if (min(low, high) <= 1e-6 * (depth * depth + x * x)) return false;
  extent = vec2((x * t - depth * r) / low, (x * t + depth * r) / high);
  return true;
}

void main() {
  vec3 start = i_start_radius.xyz;
  float radius = i_start_radius.w;
  v_start = start;
  v_axis = i_end - start;
  v_radius = radius;
  v_color = i_color;
  vec2 corner = a_corner;  // unless a sphere reaches behind the eye: the whole screen
  // A pixel in view units (orthographic) or image-plane units at unit depth (perspective).
  float margin = margin_px / (abs(u_device_scale.y) * u_half_size.y);
  if (u_orthographic) {
    // A sphere of radius r is a circle of radius r in view units at any depth.
    vec2 pa = (u_view_rotation * (start - u_eye)).xy, pb = (u_view_rotation * (i_end - u_eye)).xy;
    float reach = radius + margin;
    float len = length(pb - pa);
    vec2 along = len > 1e-6 * radius ? (pb - pa) / len : vec2(1.0, 0.0);
    vec2 across = vec2(-along.y, along.x);
    vec2 p = (a_corner.x < 0.0 ? pa : pb) + reach * (a_corner.x * along + a_corner.y * across);
    corner = p * u_device_scale;
  } else {
    vec3 a = u_view_rotation * (start - u_eye), b = u_view_rotation * (i_end - u_eye);
    if (-a.z > radius && -b.z > radius) {
      vec2 pa = a.xy / -a.z, pb = b.xy / -b.z;
      float len = length(pb - pa);
      vec2 along = len > 1e-6 ? (pb - pa) / len : vec2(1.0, 0.0);
      vec2 across = vec2(-along.y, along.x);
      vec2 sa, sb, qa, qb;  // the spheres' extents along and across
      if (sphere_extent(dot(a.xy, along), -a.z, radius, sa) &&
          sphere_extent(dot(b.xy, along), -b.z, radius, sb) &&
          sphere_extent(dot(a.xy, across), -a.z, radius, qa) &&
          sphere_extent(dot(b.xy, across), -b.z, radius, qb)) {
        float s = a_corner.x < 0.0 ? min(sa.x, sb.x) - margin : max(sa.y, sb.y) + margin;
        float q = a_corner.y < 0.0 ? min(qa.x, qb.x) - margin : max(qa.y, qb.y) + margin;
        corner = (s * along + q * across) * u_device_scale;
      }
    }
  }
  v_ray = u_ray_centre + corner.x * u_ray_x + corner.y * u_ray_y;
  v_origin = u_eye + corner.x * u_origin_x + corner.y * u_origin_y;
  gl_Position = vec4(corner, 0.0, 1.0);  // the depth is the fragment shader's
}
