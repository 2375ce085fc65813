#version 330 core
// A capsule ray-cast at one sample per pixel, as molecular viewers (PyMOL, Mol*) draw atoms
// and bonds: the exact surface, normal and depth, and the fraction of the pixel the capsule
// covers, from how far the pixel's view ray passes from the capsule: a one-pixel ramp
// across the silhouette, measured in pixels through the distance's screen derivative.
// renderer.cpp draws the solid figures once, every covered pixel blended over what was drawn
// before (capsules back to front), and ghosts in three passes: their fully covered pixels,
// depth and then colour, then the partly covered ones.
//
// Linear-light shading: a key light, a sky/ground hemisphere ambient and a soft highlight.
// The framebuffer is sRGB, so the colour is encoded once when it is stored.
in vec3 v_ray;
in vec3 v_origin;
flat in vec3 v_start;
flat in vec3 v_axis;
flat in float v_radius;
flat in vec4 v_color;

uniform mat4 u_view_projection;
uniform vec3 u_eye;
uniform bool u_orthographic;  // the ray starts at v_origin (perspective: all at u_eye)
uniform vec3 u_up;
uniform vec3 u_light_direction;  // unit, towards the light
// Which pixels to draw: 0 those the capsule covers fully, 1 those it covers partly, 2 both.
uniform int u_covered;

out vec4 fragment;

void main() {
  vec3 rd = normalize(v_ray);
  vec3 origin = u_orthographic ? v_origin : u_eye;
  vec3 oa = origin - v_start;
  float baba = dot(v_axis, v_axis);
  float bard = dot(v_axis, rd);
  float baoa = dot(v_axis, oa);
  float rdoa = dot(rd, oa);
  // The ray's closest approach to the axis line (at line_s along it, line_t along the ray).
  // `across` is 0 for a sphere or a ray along the axis.
  float across = baba - bard * bard;
  bool has_line = across > 1e-6 * baba;
  float line_s = has_line ? (baoa - rdoa * bard) / across : 0.0;
  float line_t = line_s * bard - rdoa;
  // The same for the segment: its nearest point to the ray, and how far the ray passes
  // outside the surface (negative where it hits).
  float s = clamp(line_s, 0.0, 1.0);
  float t = s * bard - rdoa;
  vec3 gap = oa + t * rd - s * v_axis;
  float outside = length(gap) - v_radius;
  float pixel = length(vec2(dFdx(outside), dFdy(outside)));
  float coverage = clamp(0.5 - outside / max(pixel, 1e-12), 0.0, 1.0);
  if (coverage <= 0.0 || (u_covered == 0 && coverage < 1.0) || (u_covered == 1 && coverage >= 1.0)) {
    discard;
  }

  // Where the ray hits: the first intersection with the capsule is the first with the sphere
  // around the axis point that the infinite cylinder's hit projects to, clamped to the
  // segment (beyond its ends, the end cap's sphere). That is Inigo Quilez's capsule
  // intersector with its two cases as one (llvmpipe runs both sides of every branch),
  // written with the closest approach above so that float keeps its precision far from the
  // eye. Where the ray passes just outside, the half chord is 0 and y is line_s: the point
  // of the sphere's axis nearest to the ray, so the silhouette point nearest to the ray.
  float r2 = v_radius * v_radius;
  vec3 line_gap = oa + line_t * rd - line_s * v_axis;
  float half_chord = sqrt(max(r2 - dot(line_gap, line_gap), 0.0) * baba / max(across, 1e-30));
  float y = has_line ? (baoa + (line_t - half_chord) * bard) / baba : (bard > 0.0 ? -1.0 : 2.0);
  vec3 oc = oa - clamp(y, 0.0, 1.0) * v_axis;
  float tc = -dot(rd, oc);
  vec3 gc = oc + tc * rd;
  float hit_t = tc - sqrt(max(r2 - dot(gc, gc), 0.0));
  vec3 n = normalize(oc + hit_t * rd);
  vec4 clip = u_view_projection * vec4(origin + hit_t * rd, 1.0);
  gl_FragDepth = 0.5 * clip.z / clip.w + 0.5;

  vec3 to_eye = -rd;
  float key = max(dot(n, u_light_direction), 0.0);
  // Hemisphere ambient: surfaces facing up see the sky, facing down the floor.
  float sky = 0.5 + 0.5 * dot(n, u_up);
  vec3 ambient = mix(vec3(0.16, 0.15, 0.14), vec3(0.34, 0.36, 0.40), sky);
  // A rim term lifts the silhouette off the background.
  // (Clamped: facing the eye, rounding can take the dot product past 1. Powers as
  // products: llvmpipe computes pow() as exp2(y log2(x)), two polynomials.)
  float grazing = 1.0 - clamp(dot(n, to_eye), 0.0, 1.0);
  float rim = grazing * grazing * grazing * 0.25;
  vec3 half_vector = normalize(u_light_direction + to_eye);
  float h1 = max(dot(n, half_vector), 0.0), h2 = h1 * h1, h4 = h2 * h2, h8 = h4 * h4;
  float h32 = h8 * h8 * h8 * h8;  // h8^4
  float highlight = h32 * h8 * 0.22;  // h1^40
  vec3 albedo = v_color.rgb;
  vec3 color = albedo * (ambient + 0.95 * key + rim) + vec3(highlight);
  // Premultiplied alpha: the blend is (ONE, ONE_MINUS_SRC_ALPHA) for what is blended.
  float alpha = v_color.a * coverage;
  fragment = vec4(color * alpha, alpha);
}
