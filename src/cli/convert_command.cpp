// kinema convert: a clip to BVH (ASF/AMC to BVH, or a BVH normalised).
#include <memory>
#include <string>

#include "commands.h"
#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/mocap/bvh/bvh.h"
#include "kinema/mocap/io/read_clip.h"

namespace kinema::cli {

void write_clip_as_bvh(const std::string& path, const Clip& clip, const Motion& motion,
                       Digits digits) {
  if (clip.format == ClipFormat::positions)
    throw InputError(clip.skeleton.path +
                     ": joint positions have no rotations, and a BVH needs them: write them "
                     "with 'kinema positions' (CSV or .npy), or render them as they are");
  if (clip.format == ClipFormat::bvh) return write_bvh(path, clip.skeleton, motion, digits);
  const Clip converted = bvh_from_acclaim(clip.skeleton, motion);
  write_bvh(path, converted.skeleton, converted.motion, digits);
}

bool is_bvh_path(const std::string& path) { return is_bvh(path, ""); }

void add_convert_command(CLI::App& app) {
  struct Options {
    std::string skeleton_path, motion_path, output_path;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "convert",
      "Write a clip as BVH: an ASF/AMC with its bone axes folded into the joints' offsets and "
      "rotations (every joint where kinema's forward kinematics puts the bone's start), or a "
      "BVH normalised");
  add_clip_arguments(*cmd, options->skeleton_path, options->motion_path);
  add_reading_options(*cmd);
  cmd->add_option("-o,--output", options->output_path,
                  "The BVH file to write (.bvh), or '-' for standard output (written whole once "
                  "made: nothing on an error)")
      ->required();
  cmd->callback([options] {
    check_path(options->output_path);
    if (options->output_path != "-" && !is_bvh_path(options->output_path))
      throw InputError(options->output_path + ": convert writes BVH; name the output .bvh");
    // Position channels that never change go into the OFFSETs: what a rest pose shows.
    const Clip read = load_clip(options->skeleton_path, options->motion_path);
    const Clip clip = read.format == ClipFormat::bvh ? without_constant_translations(read) : read;
    write_clip_as_bvh(options->output_path, clip, clip.motion);
  });
}

}  // namespace kinema::cli
