// The options of `kinema still`, which `kinema render --still` takes too: both fill in a
// StillRequest and run it through run_still, so that the two make one job and the same
// picture (still_command.cpp).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "kinema/mocap/io/read_clip.h"
#include "kinema/render/still.h"

namespace kinema::cli {

// A still as given: text where the check needs the library.
struct StillRequest {
  std::vector<std::string> files;  // the motions (pair_motion_files)
  std::string output_path;
  std::string size;  // default: 1200 wide, 400 high for one motion, 300 a row for more
  std::string style = render::to_string(render::StillOptions{}.style);
  int poses = 0;
  double every = 0.0;
  std::string frames, trail, names, view = "side", background, up, gl = "auto";
  std::optional<double> azimuth, elevation, bone_radius;
  bool label = false, no_ground = false;
  BvhTranslation bvh_translation = MotionReadOptions{}.bvh_translation;
  ChainOptions chain;
};

// Every option of `kinema still`, the MOTION arguments and -o included.
void add_still_options(CLI::App& command, StillRequest& request);
// --style, --poses, --every: what a still takes and a render does not.
void add_still_choice_options(CLI::App& command, StillRequest& request,
                              CLI::Option_group* group = nullptr);

// The still job the request describes (UsageError naming the option), validated, run with
// warnings printed; InputError rethrown naming the option.
void run_still(const StillRequest& request);

}  // namespace kinema::cli
