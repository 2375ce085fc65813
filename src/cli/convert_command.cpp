// kinema convert: a clip to BVH (ASF/AMC to BVH, or a BVH normalised).
#include <memory>
#include <string>

#include "commands.h"
#include "kinema/mocap/io/clip_jobs.h"

namespace kinema::cli {

void add_convert_command(CLI::App& app) {
  auto job = std::make_shared<ConvertJob>();
  CLI::App* cmd = app.add_subcommand(
      "convert",
      "Write a clip as BVH: an ASF/AMC with its bone axes folded into the joints' offsets and "
      "rotations (every joint where kinema's forward kinematics puts the bone's start), or a "
      "BVH normalised");
  add_clip_arguments(*cmd, job->skeleton_path, job->motion_path);
  add_reading_options(*cmd);
  cmd->add_option("-o,--output", job->output_path,
                  "The BVH file to write (.bvh), or '-' for standard output (written whole once "
                  "made: nothing on an error)")
      ->required();
  cmd->callback([job] {
    job->reading = reading_options();
    job->run(print_warning);
  });
}

}  // namespace kinema::cli
