#include "kinema/render/trail.h"

#include <algorithm>
#include <cmath>

#include "kinema/base/error.h"
#include "kinema/render/clip_view.h"

namespace kinema::render {

std::vector<TrailJoint> trail_joints(const Skeleton& skeleton, std::span<const std::string> names) {
  std::vector<TrailJoint> joints;
  for (const std::string& name : names) {
    if (name == "root") {
      joints.push_back({0, true});
      continue;
    }
    try {
      joints.push_back({find_joint(skeleton, name), false});
    } catch (const InputError& e) {
      throw InputError(e.what(), "trail");
    }
  }
  return joints;
}

int trail_frame_step(double frames_per_second) {
  return std::max(1, int(std::lround(frames_per_second / trail_points_per_second)));
}

std::vector<int> trail_frame_indices(int frame, int window, int step) {
  const int first = std::max(0, frame - std::max(window, 0));
  step = std::max({step, 1, (frame - first + max_trail_segments - 1) / max_trail_segments});
  std::vector<int> frames{first};
  for (int g = first / step * step + step; g < frame; g += step) frames.push_back(g);
  if (frame > first) frames.push_back(frame);
  return frames;
}

void append_fading_trail(std::span<const Eigen::Vector3f> points, std::span<const float> ages,
                         const Color& color, const Color& background, float radius,
                         Figure& figure) {
  for (std::size_t i = 1; i < points.size(); ++i) {
    const float age = std::clamp(0.5f * (ages[i - 1] + ages[i]), 0.0f, 1.0f);
    figure.capsules.push_back({points[i - 1], points[i], radius * (1.0f - 0.65f * age),
                               mix(color, background, 0.85f * age)});
  }
}

}  // namespace kinema::render
