// Each command lives in its own file and registers itself on the top-level app. The
// callback it installs runs the command; errors propagate as exceptions to main().
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace kinema::cli {

// What main() returns when a command finishes without an exception (kinema diff sets 1
// when images differ). Input errors are exceptions and always give 2.
inline int exit_status = 0;

// The SKELETON and MOTION arguments every command over a clip takes, both required.
inline void add_clip_arguments(CLI::App& command, std::string& skeleton_path,
                               std::string& motion_path,
                               const char* motion_help = "Acclaim motion (.amc)") {
  command.add_option("SKELETON", skeleton_path, "Acclaim skeleton (.asf)")->required();
  command.add_option("MOTION", motion_path, motion_help)->required();
}

void add_info_command(CLI::App& app);
void add_positions_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_batch_command(CLI::App& app);
void add_diff_command(CLI::App& app);
void add_warp_command(CLI::App& app);
void add_strip_command(CLI::App& app);

}  // namespace kinema::cli
