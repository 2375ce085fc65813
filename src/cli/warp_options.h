// The warp options shared by the commands that retime a motion (`kinema warp`, `render`
// and `strip`): one of --map, --map-file, --speed, --fps, plus --fps-in for the source rate.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <optional>
#include <string>

#include "kinema/mocap/io/read_clip.h"
#include "kinema/mocap/motion.h"
#include "kinema/mocap/timewarp.h"
#include "usage.h"
#include "validators.h"

namespace kinema::cli {

struct WarpOptions {
  std::string map;       // "OLD:NEW[,OLD:NEW...]", AMC frame numbers
  std::string map_file;  // a CSV of NEW,OLD frame pairs (kinema align's)
  double speed = 0.0;    // checked by speed_warp (> 0)
  double fps = 0.0;      // checked by the library (timewarp.h: > 0)
  double fps_in = 0.0;   // 0: keep the motion's own rate
  CLI::Option* map_option = nullptr;
  CLI::Option* map_file_option = nullptr;
  CLI::Option* speed_option = nullptr;
  CLI::Option* fps_option = nullptr;
  CLI::Option* fps_in_option = nullptr;

  // Whether one of --map, --map-file, --speed, --fps was given.
  bool requested() const { return *map_option || *map_file_option || *speed_option || *fps_option; }
};

// Adds the options to `command` in a "Time warp" group and returns the group, so a command
// can add its own alternatives to it (strip's --after). With `required`, exactly one of the
// group's options must be given; without, at most one.
inline CLI::Option_group* add_warp_options(CLI::App& command, WarpOptions& options, bool required) {
  CLI::Option_group* group =
      command.add_option_group("Time warp", "How to retime the motion (one of these)");
  options.map_option = group->add_option(
      "--map", options.map,
      "Keyframe retiming OLD:NEW[,OLD:NEW...] in frame numbers (AMC's, or from 0 for BVH): "
      "old frame OLD lands on new "
      "frame NEW, linear in between; the first frame stays, and after the last pin the motion "
      "plays on at its own speed. Pins must increase in both columns");
  options.map_file_option = group->add_option(
      "--map-file", options.map_file,
      "Retiming by a CSV of frame pairs NEW,OLD, one a line: what 'kinema align' writes "
      "(reference_frame,motion_frame), or pairs written by hand (frame numbers as for --map, "
      "but the new frame first; a header line 'old,new' swaps the columns); linear between "
      "rows, as --map");
  options.speed_option =
      group
          ->add_option("--speed", options.speed,
                       "Uniform speed change: 2 plays twice as fast (half the frames); 0.001 to "
                       "1000, and the warped motion may have at most 1,000,000 frames")
          ->check(number_in(0.001, 1000.0));
  options.fps_option = group
                           ->add_option("--fps", options.fps,
                                        "Resample to this many frames per second, keeping the "
                                        "duration (at most 10000)")
                           ->check(frame_rate());
  if (required)
    group->require_option(1);
  else
    group->require_option(0, 1);
  options.fps_in_option =
      command
          .add_option(
              "--fps-in", options.fps_in,
              "Frames per second of the input motion (AMC files carry none; default 120, as CMU's; "
              "a BVH file's Frame Time gives its own; at most 10000)")
          ->check(frame_rate());
  return group;
}

// What `options` hold after their command line was parsed, as plain values (WarpOptions
// holds the CLI11 options too, which belong to one parse): `kinema batch` lays a manifest
// line's request over the one from its own command line.
inline WarpRequest warp_choice(const WarpOptions& options) {
  WarpRequest choice;
  if (*options.map_option) {
    choice.kind = WarpRequest::Kind::map;
    choice.map = options.map;
  } else if (*options.map_file_option) {
    choice.kind = WarpRequest::Kind::map_file;
    choice.map_file = options.map_file;
  } else if (*options.speed_option) {
    choice.kind = WarpRequest::Kind::speed;
    choice.speed = options.speed;
  } else if (*options.fps_option) {
    choice.kind = WarpRequest::Kind::fps;
    choice.fps = options.fps;
  }
  if (*options.fps_in_option) choice.fps_in = options.fps_in;
  return choice;
}

}  // namespace kinema::cli
