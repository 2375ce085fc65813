// kinema: headless renderer from Acclaim motion capture to image sequences.
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "commands.h"
#include "interrupt.h"
#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/text.h"
#include "kinema/render/gl_backend.h"
#include "usage.h"

namespace {

// What the command printed must have reached standard output: a full disk (> /dev/full), a
// closed pipe or a write error shows only when the buffer is flushed, and exit() would lose
// it silently. Status 2 and a message then, whatever the command returned.
int with_stdout_checked(int status) {
  errno = 0;
  if (std::fflush(stdout) == 0 && !std::ferror(stdout)) return status;
  const int error = errno;
  std::fprintf(stderr, "kinema: cannot write standard output%s%s\n", error ? ": " : "",
               error ? std::strerror(error) : "");
  return 2;
}

int run(int argc, char** argv);

}  // namespace

int main(int argc, char** argv) { return with_stdout_checked(run(argc, argv)); }

namespace {

// What the program takes before or after any command: --version, --max-input-size (its
// text into `max_input_size`, which must outlive the parse).
void add_program_options(CLI::App& app, std::string& max_input_size) {
  app.set_version_flag("--version", [] {
    std::string backends;
    for (kinema::render::GlBackend b : kinema::render::built_gl_backends())
      backends += (backends.empty() ? "" : ", ") + std::string(kinema::render::gl_backend_name(b));
    return "kinema " KINEMA_VERSION " (OpenGL backends: " + backends + ")";
  });
  app.failure_message(CLI::FailureMessage::simple);
  // Accepted before or after the command's name.
  app.fallthrough();
  app.add_option("--max-input-size", max_input_size,
                 "Refuse input files larger than this: bytes, or with K, M, G (default 2G)")
      ->each([](const std::string& text) {
        std::uint64_t bytes = 0;
        if (!kinema::parse_byte_size(text, bytes))
          throw CLI::ValidationError(kinema::quote(text) +
                                     " is not a size such as 4096, 500M or 4G");
        kinema::set_max_input_bytes(bytes);
      });
}

// Every command, in the order --help lists them.
void add_commands(CLI::App& app) {
  kinema::cli::add_help_command(app);
  kinema::cli::add_info_command(app);
  kinema::cli::add_positions_command(app);
  kinema::cli::add_render_command(app);
  kinema::cli::add_batch_command(app);
  kinema::cli::add_diff_command(app);
  kinema::cli::add_warp_command(app);
  kinema::cli::add_strip_command(app);
  kinema::cli::add_convert_command(app);
  kinema::cli::add_still_command(app);
  kinema::cli::add_align_command(app);
}

int run(int argc, char** argv) {
  kinema::cli::handle_interruptions();
  kinema::cli::program_arguments.assign(argv, argv + argc);
  // Named here: CLI11 would take argv[0], the build path, for the usage lines.
  CLI::App app{"kinema: Acclaim ASF/AMC and BVH motion capture to images, without a display",
               "kinema"};
  app.require_subcommand(1);
  std::string max_input_size;
  add_program_options(app, max_input_size);
  add_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line and a hint; status 2 for every usage error.
    kinema::cli::print_usage_error(app, kinema::cli::usage_message(app, e));
    return 2;
  } catch (const kinema::cli::UsageError& e) {
    kinema::cli::print_usage_error(app, e.what());
    return 2;
  } catch (const kinema::InputError& e) {
    // Escaped here as well as where tokens are quoted: paths and option values reach the
    // message unquoted too.
    std::fprintf(stderr, "kinema: %s\n",
                 kinema::escape_for_terminal(kinema::cli::with_option_hint(e.what())).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kinema: internal error: %s\n",
                 kinema::escape_for_terminal(e.what()).c_str());
    return 3;
  }
  return kinema::cli::exit_status;
}

}  // namespace
