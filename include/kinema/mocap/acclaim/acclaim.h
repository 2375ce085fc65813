// Reading Acclaim ASF skeletons and AMC motions, and writing AMC motions.
//
// Follows the Acclaim Skeleton File Definition V1.10 (M. Schafer). Whitespace includes
// tabs, commas and parentheses; `#` starts a comment; CRLF line endings are accepted.
// Every error is an InputError reading "path:line: what is wrong".
//
// AMC specifics: `:FULLY-SPECIFIED`, `:DEGREES`/`:RADIANS` (without either, the ASF's
// angle unit), `:FORCE-ALL-JOINTS-BE-3DOF` (mocapPlayer's: every bone with DOFs is given
// rx ry rz, see force_all_joints_3dof); bones may appear in any order within a frame. A bone
// absent from every frame keeps zero in all its channels (its rest pose); one missing from
// some frames only is damaged data, an error unless read leniently. Values for a bone
// without DOFs must be zero. Frame numbers must increase by one. docs/acclaim.md has the
// dialects of other exporters. AMC has no frame rate: kinema writes one in a comment,
// `# kinema: frames-per-second 30`, and reads it back (src/mocap/acclaim/amc_frame_rate.h); without
// it the motion has the default rate.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "kinema/base/number_format.h"
#include "kinema/mocap/motion.h"
#include "kinema/mocap/skeleton.h"
#include "kinema/mocap/skeleton_builder.h"

namespace kinema {

// `path` is used in messages only. parse_asf is build_skeleton(read_asf_document(...)).
// Each reader first checks that the text looks like its kind (file_kind.h).
SkeletonDocument read_asf_document(std::string_view text, const std::string& path);
Skeleton parse_asf(std::string_view text, const std::string& path);
// Warnings (leniency's, "path:line: ...") are appended to `warnings` when given; the library
// prints nothing. A :FORCE-ALL-JOINTS-BE-3DOF file read with a skeleton that was not widened
// for it has its added rotations checked to be zero instead.
Motion parse_amc(std::string_view text, const std::string& path, const Skeleton& skeleton,
                 const MotionReadOptions& options = {},
                 std::vector<std::string>* warnings = nullptr);

Skeleton read_asf(const std::string& path);
Motion read_amc(const std::string& path, const Skeleton& skeleton,
                const MotionReadOptions& options = {},
                std::vector<std::string>* warnings = nullptr);

// Whether an AMC's header holds :FORCE-ALL-JOINTS-BE-3DOF.
bool amc_forces_all_joints_3dof(std::string_view text);

// The skeleton an AMC with :FORCE-ALL-JOINTS-BE-3DOF is for, as mocapPlayer widens it: every
// bone with DOFs gets the rotations rx, ry, rz it lacks, appended in that order after its
// own (the order the file gives the values in), and turns x, y, z (R = Rz·Ry·Rx, the order
// mocapPlayer applies them in; Bone::forced_rotations). Bones without DOFs stay without.
Skeleton force_all_joints_3dof(Skeleton skeleton);

// Writes `:FULLY-SPECIFIED`, the angle unit, then every frame with every non-root bone
// that has DOFs, in ASF bone order and DOF order. Written to a temporary name and renamed.
// Numbers as number_format.h writes them: `digits` is Digits::computed for a warp's output.
std::string format_amc(const Motion& motion, const Skeleton& skeleton, bool degrees = true,
                       Digits digits = Digits::exact);
void write_amc(const std::string& path, const Motion& motion, const Skeleton& skeleton,
               bool degrees = true, Digits digits = Digits::exact);

}  // namespace kinema
