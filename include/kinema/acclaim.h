// Reading Acclaim ASF skeletons and AMC motions, and writing AMC motions.
//
// Follows the Acclaim Skeleton File Definition V1.10 (M. Schafer). Whitespace includes
// tabs, commas and parentheses; `#` starts a comment; CRLF line endings are accepted.
// Every error is an InputError reading "path:line: what is wrong".
//
// AMC specifics: `:FULLY-SPECIFIED`, `:DEGREES`/`:RADIANS` (without either, the ASF's
// angle unit); bones may appear in any order within a frame, and a bone that is missing
// from a frame keeps zero in all its channels. Frame numbers must increase by one. AMC has
// no frame rate: kinema writes one in a comment, `# kinema: frames-per-second 30`, and
// reads it back (src/amc_frame_rate.h); without it the motion has the default rate.
#pragma once

#include <string>
#include <string_view>

#include "kinema/motion.h"
#include "kinema/number_format.h"
#include "kinema/skeleton.h"
#include "kinema/skeleton_builder.h"

namespace kinema {

// `path` is used in messages only. parse_asf is build_skeleton(read_asf_document(...)).
SkeletonDocument read_asf_document(std::string_view text, const std::string& path);
Skeleton parse_asf(std::string_view text, const std::string& path);
Motion parse_amc(std::string_view text, const std::string& path, const Skeleton& skeleton);

Skeleton read_asf(const std::string& path);
Motion read_amc(const std::string& path, const Skeleton& skeleton);

// Writes `:FULLY-SPECIFIED`, the angle unit, then every frame with every non-root bone
// that has DOFs, in ASF bone order and DOF order. Written to a temporary name and renamed.
// Numbers as number_format.h writes them: `digits` is Digits::computed for a warp's output.
std::string format_amc(const Motion& motion, const Skeleton& skeleton, bool degrees = true,
                       Digits digits = Digits::exact);
void write_amc(const std::string& path, const Motion& motion, const Skeleton& skeleton,
               bool degrees = true, Digits digits = Digits::exact);

}  // namespace kinema
