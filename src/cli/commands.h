// Each command lives in its own file and registers itself on the top-level app. The
// callback it installs runs the command; errors propagate as exceptions to main().
#pragma once

#include <CLI/CLI.hpp>

namespace kinema::cli {

// What main() returns when a command finishes without an exception (kinema diff sets 1
// when images differ). Input errors are exceptions and always give 2.
inline int exit_status = 0;

void add_info_command(CLI::App& app);
void add_positions_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_diff_command(CLI::App& app);
void add_warp_command(CLI::App& app);
void add_strip_command(CLI::App& app);

}  // namespace kinema::cli
