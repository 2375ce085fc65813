// kinema strip: a before/after picture of a time warp, or of a motion against others.
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "gl_option.h"
#include "kinema/base/error.h"
#include "kinema/render/strip_job.h"
#include "kinema/render/video.h"
#include "render_options.h"
#include "size_option.h"
#include "validators.h"
#include "warp_options.h"

namespace kinema::cli {
namespace {

// The command's values, as parsed.
struct StripArguments {
  std::string skeleton_path, motion_path, output_path;
  std::vector<std::string> after_paths;
  std::string names;
  WarpOptions warp;
  std::string cell = std::to_string(render::StripOptions{}.cell_width) + "x" +
                     std::to_string(render::StripOptions{}.cell_height);
  std::string background = render::to_hex(render::ClipOptions{}.background);
  std::optional<double> azimuth, elevation;
  std::string look_at;
  int columns = render::StripOptions{}.columns;
  bool overlay = false;
  std::string camera = "column";
  std::optional<double> fps_out;
  std::string gl = "auto";
  std::vector<double> fps_after;
  bool align = false;
  std::optional<double> align_window;
};

// The first motion and the --after ones, paired as render's MORE are: an AMC takes the
// nearest ASF before it, the first motion's or one given with --after.
void set_motions(render::StripJob& job, const StripArguments& o) {
  job.skeleton_path = o.skeleton_path;
  job.motion_path = o.motion_path;
  if (o.after_paths.empty()) return;
  std::vector<std::string> files{o.skeleton_path};
  if (!o.motion_path.empty()) files.push_back(o.motion_path);
  files.insert(files.end(), o.after_paths.begin(), o.after_paths.end());
  const std::vector<render::SceneInput> motions = pair_motion_files(files);
  job.skeleton_path = motions[0].skeleton_path;
  job.motion_path = motions[0].motion_path;
  job.after.assign(motions.begin() + 1, motions.end());
}

// What the strip compares: a warp of the clip, or other motions (aligned or not).
void add_comparison_options(CLI::App* cmd, const std::shared_ptr<StripArguments>& o) {
  CLI::Option_group* warp = add_warp_options(*cmd, o->warp, /*required=*/false);
  warp->add_option(
          "--after", o->after_paths,
          "Compare with this motion instead of a warp of the clip; once per motion, a row each "
          "under the first in its own colours (those of 'kinema render' with several motions). "
          "Each may have a skeleton of its own: a BVH file, joint positions (with --chain, which "
          "goes to every file of joint positions), or an AMC motion, which takes the nearest "
          "ASF skeleton before it ('a.asf 1.amc --after 2.amc' is two motions of a.asf; "
          "'--after b.asf --after 3.amc' a motion of b.asf). Motions are synchronised by time "
          "(each at its own rate); a column shows each at its frame nearest the instant")
      ->allow_extra_args(false);
  warp->require_option(1);
  cmd->add_flag("--align", o->align,
                "Align each --after motion to the first one (dynamic time warping, as 'kinema "
                "align' with its defaults) and show it aligned: its row plays the matching "
                "frames. With one --after, the plot shows the warp curve over a heat map of "
                "how alike each pair of frames is, with the DTW path; with more, there is no "
                "plot (each has a curve of its own: strip one at a time to see it)");
  cmd->add_option("--align-window", o->align_window,
                  "With --align: the band's half width in seconds, as align's --window "
                  "(default a tenth of the longer motion)")
      ->check(number_in(0.0, 1e6));
  cmd->add_option("--fps-after", o->fps_after,
                  "Frames per second of the --after motions: once for all of them, or once per "
                  "--after in their order (default: what each file records, else 120, as for "
                  "the first motion; --fps-in is the first motion's alone)")
      ->check(frame_rate())
      ->allow_extra_args(false);
  cmd->add_option("--names", o->names,
                  "The rows' names in the left margin, separated by commas, the first motion's "
                  "first (default: the files' stems; for a warp, original and warped)")
      ->type_name("LIST");
}

// The output and the strip's layout.
void add_layout_options(CLI::App* cmd, const std::shared_ptr<StripArguments>& o) {
  cmd->add_option("-o,--output", o->output_path,
                  "The strip image (.png, or any image format), or a video of the comparison "
                  "(.mp4, .mkv, .webm, .gif): the motions side by side, a cell each (or the "
                  "overlay), at the same instant, the warp curve beneath with a cursor at that "
                  "instant")
      ->required();
  cmd->add_option("--columns", o->columns, "Number of instants shown")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--cell", o->cell, "Size of one cell WIDTHxHEIGHT")->capture_default_str();
  cmd->add_flag("--overlay", o->overlay,
                "One row: the warped figure (or every --after motion, in its colours) over a "
                "translucent ghost of the original");
  cmd->add_option("--camera", o->camera,
                  "column: one camera per column, shared by every row, framing their figures "
                  "at that instant; fixed: one camera for every cell, framing every whole "
                  "motion (a video always uses fixed)")
      ->check(CLI::IsMember({"column", "fixed"}))
      ->capture_default_str();
  const auto rate_text = [](render::VideoFormat format) {
    return std::to_string(int(render::default_frames_per_second(format)));
  };
  cmd->add_option("--fps-out", o->fps_out,
                  "Frames per second of a video (-o NAME.mp4, .mkv, .webm, .gif), 1 to 240 "
                  "(default " +
                      rate_text(render::VideoFormat::mp4) + ", a GIF " +
                      rate_text(render::VideoFormat::gif) +
                      " and at most 50); it lasts as long as the longest motion")
      ->check(number_in(1.0, 240.0));
}

// The view of the cameras.
void add_view_options(CLI::App* cmd, const std::shared_ptr<StripArguments>& o) {
  cmd->add_option("--azimuth", o->azimuth,
                  "Camera angle around the up axis in degrees (default: from the side of the "
                  "travel, so motion reads left to right)")
      ->check(number_in());
  cmd->add_option("--elevation", o->elevation,
                  "Camera angle above the ground in degrees, -90 (from below) to 90 (from above)")
      ->check(number_in(render::CameraOptions::min_elevation_deg,
                        render::CameraOptions::max_elevation_deg))
      ->default_str(CLI::detail::to_string(render::CameraOptions::default_elevation_deg));
  add_look_at_option(*cmd, o->look_at);
  cmd->add_option("--background", o->background, "Background colour: #rrggbb, #rgb or a name")
      ->check(colour())
      ->capture_default_str();
}

}  // namespace

void add_strip_command(CLI::App& app) {
  auto o = std::make_shared<StripArguments>();
  CLI::App* cmd = app.add_subcommand(
      "strip",
      "Before/after comparison strip of a time warp: the original over the warped motion at "
      "the same instants, and a plot of the warp curve; or of a motion against others (ground "
      "truth over predictions), a row each");
  add_clip_arguments(*cmd, o->skeleton_path, o->motion_path, "Acclaim motion (.amc): the original");
  add_reading_options(*cmd);
  add_comparison_options(cmd, o);
  add_layout_options(cmd, o);
  add_view_options(cmd, o);
  add_gl_option(*cmd, o->gl);

  cmd->callback([o] {
    render::StripJob job;
    job.skeleton_path = o->skeleton_path;
    job.motion_path = o->motion_path;
    job.warp = warp_choice(o->warp);
    set_motions(job, *o);
    job.fps_after = o->fps_after;
    if (!o->names.empty()) job.names = split_commas(o->names);
    job.align = o->align;
    job.align_options.window_seconds = o->align_window;
    if (*o->warp.map_option) job.warp_label = "--map " + o->warp.map;
    if (*o->warp.map_file_option) job.warp_label = "--map-file " + o->warp.map_file;
    if (*o->warp.speed_option) job.warp_label = "--speed " + CLI::detail::to_string(o->warp.speed);
    if (*o->warp.fps_option) job.warp_label = "--fps " + CLI::detail::to_string(o->warp.fps);
    job.reading = motion_reading;
    job.chain = chain_reading;
    job.output_path = o->output_path;
    render::StripOptions& strip = job.strip;
    parse_size("--cell", o->cell, strip.cell_width, strip.cell_height);
    strip.columns = o->columns;
    strip.overlay = o->overlay;
    strip.camera = o->camera == "fixed" ? render::StripCamera::fixed : render::StripCamera::column;
    strip.clip.background = render::parse_color(o->background);
    strip.clip.camera.azimuth_deg = o->azimuth;
    strip.clip.camera.elevation_deg = o->elevation;
    strip.clip.camera.look_at = o->look_at;
    job.fps_out = o->fps_out;
    try {
      render::StripRun run;
      run.gl = to_gl_backend(o->gl);
      run.warn = [](const std::string& warning) { print_warnings({warning}); };
      job.run(run);
    } catch (const InputError& e) {
      if (e.subject() == "names" || e.subject() == "after")
        throw UsageError("--" + e.subject() + ": " + e.what());
      rethrow_naming_option(e);
    }
  });
}

}  // namespace kinema::cli
