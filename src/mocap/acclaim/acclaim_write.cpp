// Writing AMC motions (acclaim.h).

#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "amc_frame_rate.h"
#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/number_format.h"
#include "kinema/mocap/acclaim/acclaim.h"

namespace kinema {

std::string format_amc(const Motion& motion, const Skeleton& skeleton, bool degrees,
                       Digits digits) {
  if (motion.channel_count != skeleton.channel_count)
    throw InputError("format_amc: the motion has " + std::to_string(motion.channel_count) +
                     " channels per frame but the skeleton " +
                     std::to_string(skeleton.channel_count));
  std::string out;
  out.reserve(std::size_t(motion.frame_count()) * skeleton.bones.size() * 40 + 128);
  out += "# written by kinema\n";
  out += frame_rate_comment(motion.frames_per_second);  // AMC has no field for it
  out += ":FULLY-SPECIFIED\n";
  // A skeleton widened for mocapPlayer's files is written the same way, readable with its ASF.
  if (skeleton.all_joints_3dof) out += ":FORCE-ALL-JOINTS-BE-3DOF\n";
  out += degrees ? ":DEGREES\n" : ":RADIANS\n";
  for (int f = 0; f < motion.frame_count(); ++f) {
    const std::span<const double> frame = motion.frame(f);
    out += std::to_string(motion.frame_number(f));
    out += '\n';
    // Bones in the skeleton's order (root first, parents before children).
    for (const Bone& bone : skeleton.bones) {
      if (bone.dofs.empty()) continue;
      out += bone.name;
      for (std::size_t d = 0; d < bone.dofs.size(); ++d) {
        const double value = frame[std::size_t(bone.channel_offset) + d];
        out += ' ';
        if (degrees && is_rotation(bone.dofs[d]))
          append_degrees(out, value, digits);
        else if (is_rotation(bone.dofs[d]))  // radians: no short decimal to come back to,
          append_number(out, value);         // so exact, and an identity warp is bit for bit
        else
          append_number(out, value, digits);
      }
      out += '\n';
    }
  }
  return out;
}

void write_amc(const std::string& path, const Motion& motion, const Skeleton& skeleton,
               bool degrees, Digits digits) {
  write_file_atomic(path, format_amc(motion, skeleton, degrees, digits));
}

}  // namespace kinema
