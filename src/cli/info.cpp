// kinema info: what a skeleton (and optionally a motion) holds.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "kinema/kinematics.h"
#include "kinema/mocap.h"
#include "validators.h"

namespace kinema::cli {

void add_info_command(CLI::App& app) {
  struct Options {
    std::string skeleton_path, motion_path;
    double fps = 0;  // 0: the motion's own
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("info", "Describe a skeleton and, optionally, a motion");
  add_clip_arguments(*cmd, options->skeleton_path, options->motion_path,
                     "Acclaim motion (.amc), optional");
  cmd->add_option("--fps-in", options->fps,
                  "Frames per second of the motion (AMC files carry none; default 120, as CMU's; "
                  "a BVH file's Frame Time gives its own)")
      ->check(frame_rate());
  cmd->callback([options] {
    Clip clip = read_clip(options->skeleton_path, options->motion_path, false);
    const Skeleton& skeleton = clip.skeleton;
    std::printf("skeleton %s\n", skeleton.path.c_str());
    if (!skeleton.name.empty()) std::printf("name     %s\n", skeleton.name.c_str());
    std::printf("units    mass %g, length %g, angle %s\n", skeleton.mass_unit, skeleton.length_unit,
                skeleton.angles_in_degrees ? "deg" : "rad");
    std::printf("bones    %zu (%d channels per frame)\n", skeleton.bones.size(),
                skeleton.channel_count);
    std::printf("\n  %-3s %-14s %-14s %7s  %s\n", "#", "bone", "parent", "length", "dof");
    for (std::size_t i = 0; i < skeleton.bones.size(); ++i) {
      const Bone& bone = skeleton.bones[i];
      std::string dofs;
      for (Dof dof : bone.dofs) dofs += std::string(dofs.empty() ? "" : " ") + dof_name(dof);
      std::printf("  %-3zu %-14s %-14s %7.4g  %s\n", i, bone.name.c_str(),
                  bone.parent < 0 ? "-" : skeleton.bones[bone.parent].name.c_str(), bone.length,
                  dofs.empty() ? "-" : dofs.c_str());
    }
    if (clip.motion.frame_count() == 0) return;
    Motion& motion = clip.motion;
    if (options->fps > 0) motion.frames_per_second = options->fps;
    const Bounds box = bounds(forward_kinematics(skeleton, motion));
    std::printf("\nmotion   %s\n",
                (clip.bvh ? options->skeleton_path : options->motion_path).c_str());
    std::printf("frames   %d (%d to %d)\n", motion.frame_count(), motion.first_frame,
                motion.frame_number(motion.frame_count() - 1));
    std::printf("fps      %g\n", motion.frames_per_second);
    std::printf("duration %.3f s\n", motion.duration_seconds());
    std::printf("bounds   min (%.4g, %.4g, %.4g)  max (%.4g, %.4g, %.4g)\n", box.min.x(),
                box.min.y(), box.min.z(), box.max.x(), box.max.y(), box.max.z());
  });
}

}  // namespace kinema::cli
