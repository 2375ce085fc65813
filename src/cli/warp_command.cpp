// kinema warp: retime a motion and write it as a new AMC file.
#include <memory>
#include <string>

#include "commands.h"
#include "kinema/mocap/io/clip_jobs.h"
#include "warp_options.h"

namespace kinema::cli {

void add_warp_command(CLI::App& app) {
  struct Options {
    WarpJob job;
    WarpOptions warp;
  };
  auto options = std::make_shared<Options>();
  WarpJob& job = options->job;
  CLI::App* command = app.add_subcommand(
      "warp",
      "Retime a motion (translations interpolated linearly, rotations by slerp) and write it "
      "as a new AMC file");
  add_clip_arguments(*command, job.skeleton_path, job.motion_path);
  add_reading_options(*command);
  command
      ->add_option("-o,--output", job.output_path,
                   "Where to write the warped motion (.amc; .bvh for a BVH clip, or to convert; "
                   ".npy or .csv for joint positions); "
                   "'-' writes it to standard output in the clip's own format, whole once it "
                   "is made (nothing on an error)")
      ->required();
  add_warp_options(*command, options->warp, /*required=*/true);
  command->add_flag("--radians", job.radians,
                    "Write angles in radians (:RADIANS) instead of degrees (:DEGREES)");

  command->callback([options] {
    options->job.reading = motion_reading;
    options->job.chain = chain_reading;
    options->job.warp = warp_choice(options->warp);
    options->job.run(print_warning);
  });
}

}  // namespace kinema::cli
