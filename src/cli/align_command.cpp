// kinema align: the time warp between two performances, found by dynamic time warping.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "kinema/align/align.h"
#include "kinema/base/error.h"
#include "kinema/base/text.h"
#include "render_options.h"
#include "usage.h"
#include "validators.h"

namespace kinema::cli {
namespace {

bool is_asf(const std::string& path) {
  return path.size() > 4 &&
         equal_ignoring_case(std::string_view(path).substr(path.size() - 4), ".asf");
}
bool is_amc(const std::string& path) {
  return path.size() > 4 &&
         equal_ignoring_case(std::string_view(path).substr(path.size() - 4), ".amc");
}

// REFERENCE and MOTION from the inputs: each one file (BVH, joint positions), or an ASF and
// its AMC; a lone AMC for the motion moves the reference's ASF (one skeleton, two takes).
void split_inputs(const std::vector<std::string>& inputs, AlignJob& job) {
  std::vector<std::array<std::string, 2>> clips;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    if (is_asf(inputs[k])) {
      if (k + 1 == inputs.size()) throw UsageError(inputs[k] + ": an ASF skeleton needs its AMC");
      clips.push_back({inputs[k], inputs[k + 1]});
      ++k;
    } else if (is_amc(inputs[k])) {
      if (clips.empty() || !is_asf(clips.back()[0]))
        throw UsageError(inputs[k] + ": an AMC motion goes after its ASF skeleton");
      clips.push_back({clips.back()[0], inputs[k]});
    } else {
      clips.push_back({inputs[k], ""});
    }
  }
  if (clips.size() != 2)
    throw UsageError(
        "give two motions, REFERENCE and MOTION (a BVH, joint positions, or an "
        "ASF with its AMC; an AMC alone after them shares the ASF), not " +
        std::to_string(clips.size()));
  job.reference_first = clips[0][0];
  job.reference_second = clips[0][1];
  job.motion_first = clips[1][0];
  job.motion_second = clips[1][1];
}

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%+.3f s", s);
  return text;
}

std::vector<std::string> joint_list(const std::string& text) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    std::string name = text.substr(start, comma == std::string::npos ? comma : comma - start);
    while (!name.empty() && name.front() == ' ') name.erase(0, 1);
    while (!name.empty() && name.back() == ' ') name.pop_back();
    if (!name.empty()) names.push_back(name);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return names;
}

// The command's values, as parsed.
struct Options {
  std::vector<std::string> inputs;
  std::string output_path, joints;
  std::optional<double> fps_reference, fps_motion;
  AlignJob job;
  bool quiet = false;
};

// The summary line: how far the motion is from the reference, on average and at most.
void print_summary(const AlignSummary& s) {
  char where[64];
  std::snprintf(where, sizeof where, "%.2f s", s.largest_at_seconds);
  std::fprintf(stderr,
               "kinema align: %d reference frames; the motion is %s from the reference on "
               "average, %s at most (reference frame %d, %s)\n",
               s.frames, seconds(s.mean_offset_seconds).c_str(),
               seconds(s.largest_offset_seconds).c_str(), s.largest_at_frame, where);
}

// What is compared, and the curve made of the match.
void add_curve_options(CLI::App* cmd, const std::shared_ptr<Options>& o) {
  std::string presets;
  for (const auto& [name, what] : align_presets())
    presets += (presets.empty() ? "" : "; ") + name + ": " + what;
  cmd->add_option("--joints", o->joints,
                  "The joints compared, by name or preset, separated by commas (" + presets +
                      "; default body). Each is compared by its position in the root's frame "
                      "(where the figure stands and faces taken away), in figure heights")
      ->type_name("LIST");
  cmd->add_option("--velocity-weight", o->job.options.velocity_weight,
                  "Weight of the joints' velocities (heights per second) beside their "
                  "positions; 0 compares poses alone")
      ->check(number_in(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--window", o->job.options.window_seconds,
                  "The Sakoe-Chiba band: how far (seconds) the match may stray from the "
                  "straight line between the two starts and ends (default a tenth of the "
                  "longer motion); wider finds larger warps and costs time in proportion")
      ->check(number_in(0.0, 1e6));
  cmd->add_flag("--open-end", o->job.options.open_end,
                "MOTION is a beginning of REFERENCE: its end may meet any reference frame "
                "(the CSV stops there)");
  cmd->add_option("--max-speed", o->job.options.max_speed,
                  "The curve's slope limit: the motion plays at 1/S to S times its speed")
      ->check(number_in(1.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--smoothing", o->job.options.smoothing_seconds,
                  "Seconds between the curve's knots, and the reach of each knot's fit")
      ->check(number_in(0.001, 10.0))
      ->capture_default_str();
}

// The two motions' rates.
void add_rate_options(CLI::App* cmd, const std::shared_ptr<Options>& o) {
  cmd->add_option("--fps-reference", o->fps_reference,
                  "Frames per second of REFERENCE (default: what its file records, else 120)")
      ->check(frame_rate());
  cmd->add_option("--fps-motion", o->fps_motion,
                  "Frames per second of MOTION (default: what its file records, else 120)")
      ->check(frame_rate());
}

}  // namespace

void add_align_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "align",
      "Find the time warp between two performances (dynamic time warping): for each frame of "
      "REFERENCE, the frame of MOTION that matches it, as CSV for --map-file. The path DTW "
      "finds is a staircase (frames held, frames skipped); it is made a smooth curve: "
      "least-squares parabolas fitted every --smoothing seconds, joined by a monotone cubic "
      "(Fritsch-Carlson), whose slope stays within 1/--max-speed to --max-speed. Monotone, "
      "because a plain cubic spline overshoots at a held pose and would play frames "
      "backwards; smooth, so that warp's slerp gives a motion without stutter");
  cmd->add_option("INPUTS", o->inputs,
                  "REFERENCE then MOTION, each a BVH file, joint positions (.npy or positions "
                  "CSV, with --chain), or an ASF skeleton and its AMC; an AMC alone after the "
                  "reference's pair shares its ASF. The two may have different skeletons with "
                  "the same joint names")
      ->required()
      ->expected(2, 4);
  cmd->add_option("-o,--output", o->output_path,
                  "The warp as CSV: reference_frame,motion_frame in each motion's own frame "
                  "numbers (AMC's, from 0 for BVH), one row per reference frame, after '#' "
                  "lines with the cost and the settings; '-' writes it to standard output")
      ->required();
  add_curve_options(cmd, o);
  add_rate_options(cmd, o);
  cmd->add_flag("-q,--quiet", o->quiet, "No summary line");
  add_lenient_flag(*cmd);
  add_reading_options(*cmd);

  cmd->callback([o] {
    AlignJob& job = o->job;
    split_inputs(o->inputs, job);
    job.output_path = o->output_path;
    job.options.joints = joint_list(o->joints);
    job.reference_fps = o->fps_reference;
    job.motion_fps = o->fps_motion;
    job.reading = motion_reading;
    job.chain = chain_reading;
    job.settings = {
        "reference " + job.reference_first +
            (job.reference_second.empty() ? "" : " " + job.reference_second),
        "motion " + job.motion_first + (job.motion_second.empty() ? "" : " " + job.motion_second),
        "joints " + (o->joints.empty() ? std::string("body") : o->joints)};
    AlignJob::Result result;
    try {
      result = job.run();
    } catch (const InputError& e) {
      rethrow_naming_option(e);
    }
    print_warnings(result.warnings);
    if (!o->quiet) print_summary(result.summary);
  });
}

}  // namespace kinema::cli
