// kinema: headless renderer from Acclaim motion capture to image sequences.
#include <cstdio>
#include <exception>

#include "commands.h"
#include "interrupt.h"
#include "kinema/error.h"
#include "kinema/text.h"

int main(int argc, char** argv) {
  kinema::cli::handle_interruptions();
  CLI::App app{"kinema: Acclaim ASF/AMC motion capture to images, without a display"};
  app.require_subcommand(1);
  app.failure_message(CLI::FailureMessage::simple);
  kinema::cli::add_info_command(app);
  kinema::cli::add_positions_command(app);
  kinema::cli::add_render_command(app);
  kinema::cli::add_diff_command(app);
  kinema::cli::add_warp_command(app);
  kinema::cli::add_strip_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line and a hint; status 2 for every usage error.
    std::fprintf(stderr, "kinema: %s (see 'kinema --help' or 'kinema COMMAND --help')\n",
                 kinema::escape_for_terminal(e.what()).c_str());
    return 2;
  } catch (const kinema::InputError& e) {
    // Escaped here as well as where tokens are quoted: paths and option values reach the
    // message unquoted too.
    std::fprintf(stderr, "kinema: %s\n", kinema::escape_for_terminal(e.what()).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kinema: internal error: %s\n", kinema::escape_for_terminal(e.what()).c_str());
    return 3;
  }
  return kinema::cli::exit_status;
}
