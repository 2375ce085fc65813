#include "mesh.h"

#include <cmath>
#include <numbers>

namespace kinema::render {

CapsuleMesh make_capsule_mesh(int segments, int cap_rings) {
  CapsuleMesh mesh;
  // Rings from the start pole (latitude -90°) to the equator on the start cap, then the
  // same equator again on the end cap (the cylinder between them) up to the end pole.
  struct Ring {
    double latitude;
    float along;
  };
  std::vector<Ring> rings;
  for (int i = 0; i <= cap_rings; ++i) {
    rings.push_back({-std::numbers::pi / 2 * (1.0 - double(i) / cap_rings), 0.0f});
  }
  for (int i = 0; i <= cap_rings; ++i) {
    rings.push_back({std::numbers::pi / 2 * double(i) / cap_rings, 1.0f});
  }
  const int columns = segments + 1;  // the seam is duplicated, so every ring closes
  for (const Ring& ring : rings) {
    for (int j = 0; j < columns; ++j) {
      const double angle = 2.0 * std::numbers::pi * j / segments;
      const double c = std::cos(ring.latitude);
      mesh.vertices.insert(mesh.vertices.end(),
                           {float(c * std::cos(angle)), float(c * std::sin(angle)),
                            float(std::sin(ring.latitude)), ring.along});
    }
  }
  // Between rings i (lower) and i + 1: a = (i, j), b = (i, j+1), c = (i+1, j+1), d = (i+1, j).
  // Seen from outside, the angle grows to the right and latitude upwards, so a b c and
  // a c d run counter-clockwise.
  for (std::uint32_t i = 0; i + 1 < rings.size(); ++i) {
    for (std::uint32_t j = 0; j < std::uint32_t(segments); ++j) {
      const std::uint32_t a = i * columns + j, b = a + 1, d = a + columns, c = d + 1;
      mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
    }
  }
  return mesh;
}

}  // namespace kinema::render
