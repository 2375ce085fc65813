// Motion: the frames of an Acclaim AMC file as one contiguous frames × channels array.
#pragma once

#include <span>
#include <vector>

namespace kinema {

struct Motion {
  // AMC files carry no rate; the CMU database is captured at 120 frames per second.
  static constexpr double default_frames_per_second = 120.0;

  int first_frame = 1;  // the AMC number of frame 0; numbers increase by one
  double frames_per_second = default_frames_per_second;
  int channel_count = 0;  // equals the skeleton's channel_count

  // Row f holds frame f's channels, bone by bone at each bone's channel_offset, in the
  // bone's DOF order. Rotations in radians, translations and lengths in length units.
  std::vector<double> channels;

  int frame_count() const { return channel_count ? int(channels.size() / channel_count) : 0; }
  int frame_number(int frame_index) const { return first_frame + frame_index; }
  double duration_seconds() const { return frame_count() / frames_per_second; }

  std::span<double> frame(int frame_index) {
    return {channels.data() + std::size_t(frame_index) * channel_count, std::size_t(channel_count)};
  }
  std::span<const double> frame(int frame_index) const {
    return {channels.data() + std::size_t(frame_index) * channel_count, std::size_t(channel_count)};
  }
};

}  // namespace kinema
