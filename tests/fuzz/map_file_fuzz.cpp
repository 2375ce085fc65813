// libFuzzer target: the --map-file reader (parse_warp_map_file), and the curve map_warp
// makes of its rows. The reader returns finite pins or throws InputError; the curve's
// frames stay within the motion.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "kinema/base/error.h"
#include "kinema/mocap/timewarp.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  kinema::Motion motion;
  motion.channel_count = 1;
  motion.channels.assign(500, 0.0);
  try {
    const std::vector<kinema::WarpPin> pins = kinema::parse_warp_map_file(text, "map.csv", 1);
    for (const kinema::WarpPin& pin : pins)
      if (!std::isfinite(pin.old_frame) || !std::isfinite(pin.new_frame)) std::abort();
    const kinema::WarpCurve curve = kinema::map_warp(motion, pins);
    for (int i = 0; i < curve.new_frame_count(); i += 97) {
      const double old_frame = curve.old_frame_at(i);
      if (!(old_frame >= 0 && old_frame <= 499)) std::abort();
    }
  } catch (const kinema::InputError&) {
  }
  return 0;
}
