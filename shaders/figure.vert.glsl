#version 330 core
// One instance per capsule (a bone, or a joint: a capsule whose ends coincide). The mesh
// is a unit capsule: each vertex has its outward unit normal in a frame whose z is the
// capsule's axis, and `along`, 0 for the start cap and 1 for the end cap. The instance
// places it, so one mesh serves every bone and joint of every figure.
layout(location = 0) in vec3 a_offset;
layout(location = 1) in float a_along;
layout(location = 2) in vec4 i_start_radius;
layout(location = 3) in vec3 i_end;
layout(location = 4) in vec4 i_color;  // linear RGB, alpha = figure opacity

uniform mat4 u_view_projection;

out vec3 v_normal;
out vec3 v_world;
out vec4 v_color;

void main() {
  vec3 start = i_start_radius.xyz;
  vec3 axis = i_end - start;
  float len = length(axis);
  vec3 w = len > 1e-6 ? axis / len : vec3(0.0, 0.0, 1.0);
  // Any frame around w will do: the capsule is symmetric about its axis.
  vec3 helper = abs(w.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
  vec3 u = normalize(cross(helper, w));
  vec3 v = cross(w, u);
  vec3 normal = a_offset.x * u + a_offset.y * v + a_offset.z * w;
  vec3 world = start + a_along * axis + i_start_radius.w * normal;
  v_normal = normal;
  v_world = world;
  v_color = i_color;
  gl_Position = u_view_projection * vec4(world, 1.0);
}
