// kinema positions: every bone tip's world position at every frame, as CSV.
#include <memory>
#include <string>

#include "commands.h"
#include "kinema/mocap/io/clip_jobs.h"

namespace kinema::cli {

void add_positions_command(CLI::App& app) {
  auto job = std::make_shared<PositionsJob>();
  CLI::App* cmd = app.add_subcommand(
      "positions",
      "Write each bone tip's world position per frame as CSV (frame,bone,x,y,z), or as a "
      "(frames, bones, 3) float64 .npy when the output is named .npy; for a BVH "
      "file every joint's, End Sites included (named after their joint with _end, or _end2, "
      "... when a joint has that name), frames numbered from 0. A name with a comma or a "
      "quote is quoted (RFC 4180); one starting with = + - or @ gets a leading ' so that no "
      "spreadsheet takes it for a formula");
  add_clip_arguments(*cmd, job->skeleton_path, job->motion_path);
  add_reading_options(*cmd);
  cmd->add_option("-o,--output", job->output_path,
                  "CSV file (or .npy) to write, or '-' (the default) for standard output (CSV); a "
                  "file appears whole or not at all");
  cmd->callback([job] {
    if (job->output_path.empty()) job->output_path = "-";
    job->reading = reading_options();
    job->run(print_warning);
  });
}

}  // namespace kinema::cli
