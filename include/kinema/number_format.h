// Numbers written to motion files (AMC, BVH): the shortest text that reads back as the same
// value, so that writing and re-reading changes nothing.
#pragma once

#include <string>

namespace kinema {

// The shortest text that reads back as the same double (std::to_chars' guarantee), so a
// motion written in radians re-reads bit for bit; in degrees only the unit conversion rounds.
void append_number(std::string& out, double value);

// Degrees for an angle of `radians`: the shortest decimal that a reader computing
// value · (π/180) (acclaim_read.cpp, bvh_read.cpp) turns back into exactly `radians`, so that
// a motion read from degrees and written again keeps its digits (7.11356, not
// 7.1135600000000005) and re-reads bit for bit. When no decimal does, the shortest round trip
// of the degree value. InputError when the angle is too large to write in degrees.
void append_degrees(std::string& out, double radians);

}  // namespace kinema
