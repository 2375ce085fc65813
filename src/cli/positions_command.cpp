// kinema positions: every bone tip's world position at every frame, as CSV.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "kinema/base/file.h"
#include "kinema/base/number_format.h"
#include "kinema/mocap/io/read_clip.h"
#include "kinema/mocap/kinematics.h"

namespace kinema::cli {

void add_positions_command(CLI::App& app) {
  struct Options {
    std::string skeleton_path, motion_path, output_path;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "positions",
      "Write each bone tip's world position per frame as CSV (frame,bone,x,y,z); for a BVH "
      "file every joint's, End Sites included (named after their joint with _end), frames "
      "numbered from 0");
  add_clip_arguments(*cmd, options->skeleton_path, options->motion_path);
  cmd->add_option("-o,--output", options->output_path,
                  "CSV file to write, or '-' (the default) for standard output; the whole CSV "
                  "is made before any of it is written, so an error writes none");
  cmd->callback([options] {
    const Clip clip = load_clip(options->skeleton_path, options->motion_path);
    const Skeleton& skeleton = clip.skeleton;
    const Motion& motion = clip.motion;
    const Poses poses = forward_kinematics(skeleton, motion);

    // Every coordinate in the shortest form that reads back as the same double
    // (number_format.h): nothing is lost at any magnitude, and every row follows one rule.
    // %.9g, before, dropped below 1e-6 beyond 1000 length units from the origin.
    std::string csv = "frame,bone,x,y,z\n";
    csv.reserve(std::size_t(poses.frame_count()) * skeleton.bones.size() * 64);
    for (int f = 0; f < poses.frame_count(); ++f) {
      const auto tips = poses.tips(f);
      const std::string frame = std::to_string(motion.frame_number(f)) + ",";
      for (std::size_t b = 0; b < skeleton.bones.size(); ++b) {
        csv += frame;
        csv += skeleton.bones[b].name;
        for (int axis = 0; axis < 3; ++axis) {
          csv += ',';
          append_number(csv, tips[b][axis]);
        }
        csv += '\n';
      }
    }
    write_file_atomic(options->output_path.empty() ? "-" : options->output_path, csv);
  });
}

}  // namespace kinema::cli
