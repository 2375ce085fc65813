// Writing AMC motions (acclaim.h).

#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "kinema/acclaim.h"
#include "kinema/error.h"
#include "kinema/file.h"

namespace kinema {

namespace {

// The shortest text that reads back as the same double (std::to_chars' guarantee), so a
// motion written in radians re-reads bit for bit; in degrees only the unit conversion rounds.
void append_number(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

// Degrees for an angle of `radians`: the shortest decimal that the reader, which computes
// value · (π/180) (acclaim_read.cpp), turns back into exactly `radians`, so that a motion read
// from degrees and written again keeps its digits (7.11356, not 7.1135600000000005) and
// re-reads bit for bit. When no decimal does, the shortest round trip of the degree value.
void append_degrees(std::string& out, double radians) {
  constexpr double deg_to_rad = std::numbers::pi / 180.0;
  // The inverse of the reader's step (·180 then /π overflowed to inf above about 1e306).
  const double degrees = radians / deg_to_rad;
  if (!std::isfinite(degrees))
    throw InputError("an angle of " + std::to_string(radians) +
                     " radians is too large to write in degrees (write radians instead)");
  char buffer[32];
  for (int precision = 1; precision <= 17; ++precision) {
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, degrees,
                                      std::chars_format::general, precision);
    double back = 0;
    std::from_chars(buffer, result.ptr, back);
    if (back * deg_to_rad == radians) {
      append_number(out, back);  // shortest form of that value: "90", not "9e+01"
      return;
    }
  }
  append_number(out, degrees);
}

}  // namespace

std::string format_amc(const Motion& motion, const Skeleton& skeleton, bool degrees) {
  if (motion.channel_count != skeleton.channel_count)
    throw InputError("format_amc: the motion has " + std::to_string(motion.channel_count) +
                     " channels per frame but the skeleton " +
                     std::to_string(skeleton.channel_count));
  std::string out;
  out.reserve(std::size_t(motion.frame_count()) * skeleton.bones.size() * 40 + 128);
  out += "# written by kinema\n:FULLY-SPECIFIED\n";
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
          append_degrees(out, value);
        else
          append_number(out, value);
      }
      out += '\n';
    }
  }
  return out;
}

void write_amc(const std::string& path, const Motion& motion, const Skeleton& skeleton,
               bool degrees) {
  write_file_atomic(path, format_amc(motion, skeleton, degrees));
}

}  // namespace kinema
