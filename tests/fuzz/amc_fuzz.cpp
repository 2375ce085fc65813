// libFuzzer target: the AMC reader against the sample skeleton, forward kinematics of every
// frame it accepts, and the writer: whatever the reader accepts, the writer writes in
// radians and in degrees, and the reader takes back (radians bit for bit). Anything else
// (a crash, another exception, a non-finite position, a file kinema cannot re-read) aborts.
// Read strictly and leniently, and a :FORCE-ALL-JOINTS-BE-3DOF file with the skeleton widened.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/base/error.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/mocap/kinematics.h"

namespace {
const kinema::Skeleton& skeleton() {
  static const kinema::Skeleton s = kinema::read_asf(KINEMA_SOURCE_DIR "/data/sample.asf");
  return s;
}

// Reads `text` with `s` (strictly or leniently), then checks what was accepted.
void check(std::string_view text, const kinema::Skeleton& s, bool lenient) {
  kinema::Motion motion;
  std::vector<std::string> warnings;
  try {
    motion = kinema::parse_amc(text, "fuzz.amc", s, {.lenient = lenient}, &warnings);
  } catch (const kinema::InputError&) {
    return;
  }
  const std::size_t bones = s.bones.size();
  std::vector<Eigen::Matrix3d> rotation(bones);
  std::vector<Eigen::Vector3d> start(bones), tip(bones);
  for (int f = 0; f < motion.frame_count(); ++f) {
    kinema::forward_kinematics(s, motion.frame(f), rotation, start, tip);
    for (const Eigen::Vector3d& p : tip)
      if (!p.allFinite()) std::abort();
  }
  try {
    const kinema::Motion radians =
        kinema::parse_amc(kinema::format_amc(motion, s, false), "radians.amc", s);
    if (radians.channels != motion.channels || radians.first_frame != motion.first_frame)
      std::abort();
    const kinema::Motion degrees =
        kinema::parse_amc(kinema::format_amc(motion, s, true), "degrees.amc", s);
    for (std::size_t i = 0; i < motion.channels.size(); ++i) {
      const double a = motion.channels[i], b = degrees.channels[i];
      if (!(std::abs(a - b) <= 1e-15 * std::max(1.0, std::abs(a)))) std::abort();
    }
  } catch (const kinema::InputError&) {
    std::abort();  // kinema wrote a file it refuses
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // As read_clip reads it: a :FORCE-ALL-JOINTS-BE-3DOF file with the skeleton widened.
  static const kinema::Skeleton widened = kinema::force_all_joints_3dof(skeleton());
  const kinema::Skeleton& s = kinema::amc_forces_all_joints_3dof(text) ? widened : skeleton();
  check(text, s, false);
  check(text, s, true);
  return 0;
}
