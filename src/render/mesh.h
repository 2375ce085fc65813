// The one mesh every figure is drawn with: a unit capsule (see shaders/figure.vert.glsl).
#pragma once

#include <cstdint>
#include <vector>

namespace kinema::render {

struct CapsuleMesh {
  // Per vertex: outward unit normal x, y, z in the capsule's frame (z along the axis),
  // then `along` (0 on the start cap, 1 on the end cap).
  std::vector<float> vertices;
  std::vector<std::uint32_t> indices;  // triangles, counter-clockwise seen from outside
  static constexpr int floats_per_vertex = 4;
};

// `segments` around the axis, `cap_rings` latitude steps from a pole to the equator.
CapsuleMesh make_capsule_mesh(int segments = 24, int cap_rings = 8);

}  // namespace kinema::render
