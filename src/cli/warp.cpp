// kinema warp: retime a motion and write it as a new AMC file.
#include <memory>
#include <string>

#include "commands.h"
#include "kinema/acclaim.h"
#include "kinema/timewarp.h"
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
  command
      ->add_option("-o,--output", options->output_path, "Where to write the warped motion (.amc)")
      ->required();
  add_warp_options(*command, options->warp, /*required=*/true);
  command->add_flag("--radians", options->radians,
                    "Write angles in radians (:RADIANS) instead of degrees (:DEGREES)");

  command->callback([options] {
    const Skeleton skeleton = read_asf(options->skeleton_path);
    Motion motion = read_amc(options->motion_path, skeleton);
    const WarpCurve curve = make_warp_curve(motion, options->warp);
    const Motion warped = warp_motion(skeleton, motion, curve);
    write_amc(options->output_path, warped, skeleton, !options->radians);
  });
}

}  // namespace kinema::cli
