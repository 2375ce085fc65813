// Usage errors in kinema's words. CLI11 reports a bad command line in its own texts ("A
// subcommand is required", "Could not convert: --threads = 1.5", "The following arguments
// were not expected: fixed --cam"); kinema prints one line that names the command and the
// flag, says what was expected and what it got, and guesses what a typing error meant:
//
//   kinema render: --size: expected WIDTHxHEIGHT, got 'abc' (see 'kinema render --help')
//   kinema: unknown command 'rende'; did you mean 'render'? (see 'kinema --help')
//
// Exit status 2, as for every input error.
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/base/error.h"

namespace kinema::cli {

// An option's value, or a combination of options, that a command refuses where CLI11's
// validators cannot tell (a check that needs another option, or the motion). main() prints
// it as a usage error; in a manifest line (kinema batch) it is one more InputError.
class UsageError : public InputError {
 public:
  using InputError::InputError;
};

// Edits between `a` and `b`: insertions, deletions, substitutions, and swaps of neighbours
// (the optimal string alignment distance, which git's "did you mean" also counts in). No
// Debian library fits: edlib aligns DNA, and these are a dozen words of a dozen letters.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `typed` when it is likely what was meant: at most about a third
// of its letters away (leading dashes aside), or `typed` is its beginning ("--cam" for
// "--camera"). nullopt when nothing is that close.
std::optional<std::string> closest_name(std::string_view typed,
                                        const std::vector<std::string>& candidates);

// The command that `app`'s command line names (parsed, or running), or null.
const CLI::App* selected_command(const CLI::App& app);

// What is wrong, in one line without the "kinema COMMAND: " prefix, for a CLI11 error from
// parsing `app`'s command line.
std::string usage_message(const CLI::App& app, const CLI::ParseError& error);

// A library's message (which names quantities, never options) with the option that fixes
// it, where one does: "... larger than the input limit of 2147483648 bytes
// (--max-input-size raises it)". Other messages are returned as they are.
std::string with_option_hint(const std::string& message);

// Prints "kinema COMMAND: message (see 'kinema COMMAND --help')" on standard error (without
// a command: "kinema: message (see 'kinema --help')"), escaped for the terminal.
void print_usage_error(const CLI::App& app, const std::string& message);

// `kinema help [COMMAND]`: the help of kinema or of one command, on standard output.
void add_help_command(CLI::App& app);

}  // namespace kinema::cli
