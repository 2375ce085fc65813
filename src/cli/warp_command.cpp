// kinema warp: retime a motion and write it as a new AMC file.
#include <memory>
#include <string>

#include "commands.h"
#include "kinema/base/error.h"
#include "kinema/base/text.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/mocap/io/read_clip.h"
#include "kinema/mocap/positions/write_positions.h"
#include "kinema/mocap/timewarp.h"
#include "warp_options.h"

namespace kinema::cli {

void add_warp_command(CLI::App& app) {
  struct Options {
    std::string skeleton_path, motion_path, output_path;
    WarpOptions warp;
    bool radians = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "warp",
      "Retime a motion (translations interpolated linearly, rotations by slerp) and write it "
      "as a new AMC file");
  add_clip_arguments(*command, options->skeleton_path, options->motion_path);
  add_reading_options(*command);
  command
      ->add_option("-o,--output", options->output_path,
                   "Where to write the warped motion (.amc; .bvh for a BVH clip, or to convert; "
                   ".npy or .csv for joint positions); "
                   "'-' writes it to standard output in the clip's own format, whole once it "
                   "is made (nothing on an error)")
      ->required();
  add_warp_options(*command, options->warp, /*required=*/true);
  command->add_flag("--radians", options->radians,
                    "Write angles in radians (:RADIANS) instead of degrees (:DEGREES)");

  command->callback([options] {
    const Clip clip =
        load_clip(options->skeleton_path, options->motion_path, read_options(options->warp));
    const Skeleton& skeleton = clip.skeleton;
    const WarpCurve curve = make_warp_curve(clip.motion, options->warp);
    const Motion warped = warp_motion(skeleton, clip.motion, curve);
    // A BVH clip is written as BVH; an ASF one as AMC, or as BVH when the output says .bvh.
    const bool to_stdout = options->output_path == "-";
    // Joint positions have no rotations to write as BVH or AMC: a .npy, or positions CSV.
    if (clip.format == ClipFormat::positions) {
      const std::string& out = options->output_path;
      if (is_bvh_path(out) ||
          (out.size() > 4 &&
           equal_ignoring_case(std::string_view(out).substr(out.size() - 4), ".amc")))
        throw InputError(options->output_path +
                         ": warped joint positions are written as .npy or CSV (they have no "
                         "rotations for a BVH or AMC)");
      return write_positions(options->output_path, skeleton, warped);
    }
    if (clip.format == ClipFormat::bvh || (!to_stdout && is_bvh_path(options->output_path))) {
      if (!to_stdout && !is_bvh_path(options->output_path))
        throw InputError(options->output_path + ": a warped BVH is written as BVH; name it .bvh");
      return write_clip_as_bvh(options->output_path, clip, warped, Digits::computed);
    }
    // Computed digits: a sampled value's rounding is not data (number_format.h).
    write_amc(options->output_path, warped, skeleton, !options->radians, Digits::computed);
  });
}

}  // namespace kinema::cli
