// Round steps for grids and axis ticks: the ground's grid (clip.cpp) and the warp plot's
// ticks (strip.cpp) use the same numbers a person would write.
#pragma once

#include <cmath>

namespace kinema::render {

// 1, 2 or 5 times a power of ten, the largest not above `limit` (> 0).
inline double nice_step(double limit) {
  const double power = std::pow(10.0, std::floor(std::log10(limit)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * power <= limit) return m * power;
  }
  return power;
}

}  // namespace kinema::render
