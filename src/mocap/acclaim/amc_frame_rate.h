// The frame rate of an AMC file kinema wrote. AMC has no field for it, so kinema records it
// in a comment line, which other readers skip as any `#` line:
//
//   # kinema: frames-per-second 30
//
// The writer (acclaim_write.cpp) puts it in every AMC's header; the reader
// (acclaim_read.cpp) gives the motion that rate. docs/acclaim.md describes it for users.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace kinema {

// The comment line for `frames_per_second`, with its newline: the shortest decimal that
// reads back as the same rate.
std::string frame_rate_comment(double frames_per_second);

// The rate when `line` (one line of an AMC file, as it stands) is kinema's rate comment;
// nothing for any other line. InputError "path:line: ..." when it is the comment but its
// value is not a rate from Motion::min_frames_per_second to max_frames_per_second.
std::optional<double> read_frame_rate_comment(std::string_view line, const std::string& path,
                                              int line_number);

}  // namespace kinema
