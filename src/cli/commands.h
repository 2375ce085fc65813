// Each command lives in its own file and registers itself on the top-level app. The
// callback it installs runs the command; errors propagate as exceptions to main().
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "kinema/base/number_format.h"
#include "kinema/mocap/io/read_clip.h"

namespace kinema::cli {

// What main() returns when a command finishes without an exception (kinema diff sets 1
// when images differ). Input errors are exceptions and always give 2.
inline int exit_status = 0;

// The program's argv, argv[0] included, as main() got it: what --jobs hands its workers.
inline std::vector<std::string> program_arguments;

// How every command reads its motions: --lenient (add_lenient_flag) sets it. One process
// runs one command, so the flag has one owner (clip_loading.cpp).
inline MotionReadOptions motion_reading;
void add_lenient_flag(CLI::App& command);
// --bvh-translation add|replace|auto into `rule`: motion_reading's for a command over one
// clip, a RenderOptions' for render and batch (a manifest column).
void add_bvh_translation_option(CLI::App& command, BvhTranslation& rule);
// --chain, --parents and --joint-names, the chain of joint positions (.npy, positions CSV),
// into `chain`: chain_reading for a command over one clip (load_clip reads it), a
// RenderOptions' for render and batch (manifest columns).
inline ChainOptions chain_reading;
void add_chain_options(CLI::App& command, ChainOptions& chain);
// What a command over one clip reads its clip with besides --lenient: --bvh-translation into
// motion_reading and the chain options into chain_reading.
void add_reading_options(CLI::App& command);

// `options` with motion_reading and chain_reading: how a command over one clip reads it
// (its job's ReadOptions).
ReadOptions reading_options(ReadOptions options = {});
// Warnings of lenient reading on stderr (escaped), as the jobs report them.
void print_warning(const std::string& warning);
void print_warnings(const std::vector<std::string>& warnings);

// The SKELETON and MOTION arguments every command over a clip takes: an ASF skeleton and
// an AMC motion, or one BVH file (read_clip in kinema/mocap/io/read_clip.h tells them apart); and
// --lenient. (Not add_reading_options, which render takes among its render options.)
inline void add_clip_arguments(CLI::App& command, std::string& skeleton_path,
                               std::string& motion_path,
                               const std::string& motion_help = "Acclaim motion (.amc)") {
  command
      .add_option("SKELETON", skeleton_path,
                  "Acclaim skeleton (.asf), or a BVH file (.bvh, which holds the motion too; its "
                  "frames are numbered from 0), or joint positions: a .npy of (frames, joints, "
                  "3) float32/float64, or the CSV 'kinema positions' writes, with --chain or "
                  "--parents; '-' reads it from standard input")
      ->required();
  command.add_option("MOTION", motion_path,
                     motion_help +
                         "; none after a BVH file or joint positions; '-' reads it from standard "
                         "input");
  add_lenient_flag(command);
}

void add_info_command(CLI::App& app);
void add_positions_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_batch_command(CLI::App& app);
void add_diff_command(CLI::App& app);
void add_warp_command(CLI::App& app);
void add_strip_command(CLI::App& app);
void add_still_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_align_command(CLI::App& app);

}  // namespace kinema::cli
