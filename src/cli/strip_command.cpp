// kinema strip: a before/after picture of a time warp (or of two motions).
#include <memory>
#include <string>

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
struct Options {
  std::string skeleton_path, motion_path, after_path, output_path;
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
  std::optional<double> fps_after;
  bool align = false;
  std::optional<double> align_window;
};

// What the strip compares: a warp of the clip, or another motion (aligned or not).
void add_comparison_options(CLI::App* cmd, const std::shared_ptr<Options>& o) {
  CLI::Option_group* warp = add_warp_options(*cmd, o->warp, /*required=*/false);
  warp->add_option(
      "--after", o->after_path,
      "Compare with this motion (.amc, or a .bvh with the same joints) instead of a warp "
      "of the clip");
  warp->require_option(1);
  cmd->add_flag("--align", o->align,
                "Align the --after motion to the first one (dynamic time warping, as 'kinema "
                "align' with its defaults) and show it aligned: the bottom row plays the "
                "matching frames, and the plot shows the warp curve over a heat map of how "
                "alike each pair of frames is, with the DTW path");
  cmd->add_option("--align-window", o->align_window,
                  "With --align: the band's half width in seconds, as align's --window "
                  "(default a tenth of the longer motion)")
      ->check(number_in(0.0, 1e6));
  cmd->add_option("--fps-after", o->fps_after,
                  "Frames per second of the --after motion (default: what its file records, "
                  "else 120, as for the first motion; --fps-in is the first motion's alone)")
      ->check(frame_rate());
}

// The output and the strip's layout.
void add_layout_options(CLI::App* cmd, const std::shared_ptr<Options>& o) {
  cmd->add_option("-o,--output", o->output_path,
                  "The strip image (.png, or any image format), or a video of the comparison "
                  "(.mp4, .mkv, .webm, .gif): both motions side by side (or the overlay) at the "
                  "same instant, the warp curve beneath with a cursor at that instant")
      ->required();
  cmd->add_option("--columns", o->columns, "Number of instants shown")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--cell", o->cell, "Size of one cell WIDTHxHEIGHT")->capture_default_str();
  cmd->add_flag("--overlay", o->overlay,
                "One row: the warped figure over a translucent ghost of the original");
  cmd->add_option("--camera", o->camera,
                  "column: one camera per column, shared by both rows, framing the two figures "
                  "at that instant; fixed: one camera for every cell, framing both whole "
                  "motions (a video always uses fixed)")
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
                      " and at most 50); it lasts as long as the longer motion")
      ->check(number_in(1.0, 240.0));
}

// The view of the cameras.
void add_view_options(CLI::App* cmd, const std::shared_ptr<Options>& o) {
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
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "strip",
      "Before/after comparison strip of a time warp: the original over the warped motion at "
      "the same instants, and a plot of the warp curve");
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
    job.after_path = o->after_path;
    job.fps_after = o->fps_after;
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
      rethrow_naming_option(e);
    }
  });
}

}  // namespace kinema::cli
