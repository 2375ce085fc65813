#include <cstdio>

#include "commands.h"
#include "kinema/base/error.h"
#include "kinema/base/text.h"
#include "kinema/mocap/bvh/bvh.h"
#include "kinema/mocap/joint_positions.h"

namespace kinema::cli {

void add_lenient_flag(CLI::App& command) {
  command.add_flag("--lenient", motion_reading.lenient,
                   "Read damaged motion data with a warning: in an AMC, a bone missing from "
                   "some frames (held at its previous values) or a last line cut short (left "
                   "out); in a BVH, a last frame row cut short (left out) or fewer rows than "
                   "'Frames:' gives");
}

void add_bvh_translation_option(CLI::App& command, BvhTranslation& rule) {
  std::vector<std::string> names;
  for (BvhTranslation r : {BvhTranslation::add, BvhTranslation::replace, BvhTranslation::automatic})
    names.push_back(bvh_translation_name(r));
  command
      .add_option_function<std::string>(
          "--bvh-translation",
          [&rule](const std::string& name) { rule = bvh_translation_from_name(name).value(); },
          "What a BVH joint's position channels mean beside its OFFSET: add (a displacement "
          "from it, as three.js reads them), replace (its whole local position, as Blender "
          "reads them), auto (per joint: replace when the first frame's channels are at least "
          "twice as close to the OFFSET as to zero; docs/bvh-dialects.md)")
      ->check(CLI::IsMember(names))
      ->default_str(bvh_translation_name(MotionReadOptions{}.bvh_translation));
}

void add_chain_options(CLI::App& command, ChainOptions& chain) {
  std::string presets;
  for (const Chain& preset : chains())
    presets += (presets.empty() ? "" : "; ") + preset.name + ": " +
               std::to_string(preset.joints.size()) + " joints";
  command
      .add_option("--chain", chain.chain,
                  "The joints of joint positions (.npy, positions CSV), a preset: " + presets +
                      " (HumanML3D's new_joints are t2m)")
      ->type_name("NAME");
  command
      .add_option("--parents",
                  "Instead of --chain: each joint's parent, by index, -1 for a root "
                  "(e.g. -1,0,1,2 for a chain of four)")
      ->type_name("LIST")
      ->each([&chain](const std::string& text) {
        try {
          chain.parents = parse_parents(text);
        } catch (const InputError& e) {
          throw CLI::ValidationError(e.what());
        }
      });
  command
      .add_option("--joint-names",
                  "Names for joint positions' joints, separated by commas (default: the "
                  "preset's, a CSV's own, else joint_0, joint_1, ...); left and right are read "
                  "from them")
      ->type_name("LIST")
      ->each([&chain](const std::string& text) {
        try {
          chain.joint_names = parse_joint_names(text);
        } catch (const InputError& e) {
          throw CLI::ValidationError(e.what());
        }
      });
}

void add_reading_options(CLI::App& command) {
  add_bvh_translation_option(command, motion_reading.bvh_translation);
  add_chain_options(command, chain_reading);
}

void print_warning(const std::string& warning) {
  std::fprintf(stderr, "kinema: warning: %s\n", escape_for_terminal(warning).c_str());
}

void print_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) print_warning(w);
}

ReadOptions reading_options(ReadOptions options) {
  options.motion = motion_reading;
  options.chain = chain_reading;
  return options;
}

}  // namespace kinema::cli
