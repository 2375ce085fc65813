// Numbers written to motion files (AMC, BVH) and to positions CSV: the shortest text that
// reads back as the same value, so that writing and re-reading changes nothing.
#pragma once

#include <string>

namespace kinema {

// How close the written digits must come to the value.
enum class Digits {
  // The shortest text that reads back as the same double (std::to_chars' guarantee): a
  // motion written in radians re-reads bit for bit.
  exact,
  // For values a warp computed: their last bits are the rounding of lerp and slerp, which
  // the exact form prints (23.50285 lerped comes out one ulp off, 23.502850000000002). The
  // shortest decimal within that rounding instead: 2 units in the last place of a number;
  // for an angle also 1e-12 rad (slerp and the Euler angles taken back out of its rotation
  // left up to 1.4e-14 rad on the sample walk: 2.8100529999992 for 2.810053 degrees; 1e-12
  // rad moves a bone's tip by 1e-12 of its length). A value copied from a whole frame keeps
  // its file's digits: no shorter decimal lies that close to a number of 15 significant
  // digits or fewer, or to an angle of 10 decimal places or fewer in degrees (files have 6).
  computed,
};

void append_number(std::string& out, double value, Digits digits = Digits::exact);

// Degrees for an angle of `radians`: the shortest decimal that a reader computing
// value · (π/180) (acclaim_read.cpp, bvh_read.cpp) turns back into exactly `radians` (or,
// computed, to within the rounding above), so that a motion read from degrees and written
// again keeps its digits (7.11356, not 7.1135600000000005) and re-reads bit for bit. When
// no decimal does, the shortest round trip of the degree value. InputError when the angle
// is too large to write in degrees.
void append_degrees(std::string& out, double radians, Digits digits = Digits::exact);

}  // namespace kinema
